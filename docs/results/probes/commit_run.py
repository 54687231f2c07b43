"""Copy a probe run's CSVs into docs/results and record beside them what the suites record in run.json: the
training config (from the run's latest checkpoint), seed, the commit the run was started from, the machine, and
the wall time its log reports (issue 9: "each run's config, seed, commit and machine are recorded beside its CSV").
The machine is the one the run started on (its machines.jsonl, every start listed under "starts"); a run older
than that log gets this process's machine, marked so.

  .venv/bin/python docs/results/probes/commit_run.py RUN_DIR DEST_PREFIX --started-at COMMIT
  # writes DEST_PREFIX.evals.csv, DEST_PREFIX.episodes.csv and DEST_PREFIX.run.json
"""
import argparse
import json
import re
import shutil
from pathlib import Path

from simlauncher.machine import machine_info
from simlauncher.rl.train_loop import read_machine_log, saved_config


def log_summary(run_dir: Path) -> dict:
    """env_steps and wall_s from the JSON result `simlauncher train` printed at the end of RUN_DIR.log: the last
    one, since a resumed run appends its log (warm_probe_run.sh) and each finished session prints its own."""
    log = run_dir.with_name(run_dir.name + ".log")
    text = log.read_text(errors="replace") if log.is_file() else ""
    found = {k: float(m[-1]) for k in ("env_steps", "wall_s") if (m := re.findall(rf'"{k}": ([0-9.]+)', text))}
    found["divergence_warnings"] = text.count("The simulation is unstable")
    return found


def machine_record(run_dir: Path) -> dict:
    """The machine of the run's first start and every start, from its machines.jsonl; where the run predates that
    log, this process's machine (right only when the run was made here with the same DNNL_MAX_CPU_ISA)."""
    starts = read_machine_log(run_dir)
    if starts:
        return {"machine": starts[0], "starts": starts}
    return {"machine": machine_info(), "machine_source": "commit_run.py (the run has no machines.jsonl)"}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir", type=Path)
    p.add_argument("dest_prefix")
    p.add_argument("--started-at", required=True, help="the commit the run was started from (git log at start)")
    a = p.parse_args()
    try:
        ck, config = saved_config(a.run_dir)
    except FileNotFoundError as exc:
        raise SystemExit(str(exc)) from None
    for name in ("evals.csv", "episodes.csv"):
        shutil.copyfile(a.run_dir / name, f"{a.dest_prefix}.{name}")
    record = {"run_dir": str(a.run_dir), "checkpoint": ck.name, "seed": config.get("seed"), "config": config,
              "git_commit": a.started_at, **machine_record(a.run_dir), **log_summary(a.run_dir)}
    Path(f"{a.dest_prefix}.run.json").write_text(json.dumps(record, indent=2, default=str) + "\n")
    print(f"wrote {a.dest_prefix}.{{evals.csv,episodes.csv,run.json}}")


if __name__ == "__main__":
    main()
