"""Does a suite run have the same training config as a probe run? (issue 9: configs/experiments/best_recipes.yaml
against the probe scripts' runs in the results tables.)

  .venv/bin/python docs/results/probes/suite_vs_probe.py SUITE.yaml RUN_ID=PROBE_RUN_DIR [...]

For each pair it prints the TrainConfig fields that differ between the suite's run and the config saved in the probe
run's latest checkpoint. Fields that name where things are written (out_dir) or how the run was started (resume,
progress) are skipped, and so are demo globs for buffers the method's mix does not sample, which the training loop
never loads (simlauncher/rl/train_loop.py `_demo_buffers`), and a BC export the method only takes its encoder from.
Exit status 1 when any pair differs in anything else.
"""
import argparse
import sys

from simlauncher.experiments.runner import config_json
from simlauncher.experiments.suite import load_suite
from simlauncher.rl.methods import method_config, needs_bc
from simlauncher.rl.train_loop import saved_config
from simlauncher.task_spec import get_task

SKIP = {"out_dir", "resume", "progress"}


def unread_inputs(cfg: dict) -> set[str]:
    """Input fields the method ignores: demos outside its mix; the BC when it only takes the encoder from it."""
    agent, mix = method_config(cfg["method"], get_task(cfg["task"]), **cfg.get("agent_overrides", {}))
    fr = mix.as_dict()
    out = {f"{n}_demos" for n in ("sim", "real") if fr.get(n, 0) == 0}
    return out | ({"bc", "encoder"} if not needs_bc(agent) else set())


def encoder_file(cfg: dict) -> str | None:
    return cfg.get("bc") or cfg.get("encoder")


def compare(suite_cfg: dict, probe_cfg: dict) -> list[str]:
    skip = SKIP | unread_inputs(suite_cfg)
    diffs = [f"{k}: suite {suite_cfg.get(k)!r}, probe {probe_cfg.get(k)!r}" for k in sorted(set(suite_cfg) | set(probe_cfg))
             if k not in skip and _norm(suite_cfg.get(k)) != _norm(probe_cfg.get(k))]
    if "bc" in skip and encoder_file(suite_cfg) != encoder_file(probe_cfg):
        diffs.append(f"encoder: suite {encoder_file(suite_cfg)!r}, probe {encoder_file(probe_cfg)!r}")
    return diffs


def _norm(v):
    """Demo globs as the sorted folders they name ('dir/*' and 'dir' find the same bags, msgs_py.bag_io.find_bags)."""
    if isinstance(v, (list, tuple)) and all(isinstance(x, str) for x in v):
        return sorted(x[:-2] if x.endswith("/*") else x for x in v)
    return v


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("suite")
    p.add_argument("pairs", nargs="+", metavar="RUN_ID=PROBE_RUN_DIR")
    a = p.parse_args()
    runs = {r.run_id: r for r in load_suite(a.suite).runs}
    bad = 0
    for pair in a.pairs:
        run_id, _, probe = pair.partition("=")
        if run_id not in runs:
            raise SystemExit(f"{run_id}: not a run of {a.suite} (see `simlauncher experiment {a.suite} --dry-run`)")
        try:
            probe_cfg = saved_config(probe)[1]
        except FileNotFoundError as exc:
            raise SystemExit(str(exc)) from None
        diffs = compare(config_json(runs[run_id].config), probe_cfg)
        print(f"{run_id} vs {probe}: " + ("same config" if not diffs else "DIFFERENT\n  " + "\n  ".join(diffs)))
        bad += bool(diffs)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
