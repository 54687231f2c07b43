"""``simlauncher demo`` (``make demo``): the main job, end to end, on the simulated robot.

It runs pick_place's best recipe (docs/results.md, "Where each task stands") through the four ROS 2 processes,
at a smaller RL budget:

1. ``D_sim``: scripted-expert rollouts in the ``twin`` profile → post-rendered, camera-randomised,
   background-masked MCAP bags (100 by default: the recipe's D_sim, episode for episode).
2. The launch BC: the shipped export ``artifacts/pick_place/launch_bc_policy.rec`` (95 % alone in ``real``;
   artifacts/README.md has its commands), or one trained here on D_sim with ``--train-bc``.
3. ``D_real``: the BC rolls out on the robot — the sim in its ``real`` profile behind the same ROS interface
   as the Franka driver — through the actor's ``collect`` mode; successes are kept as bags.
4. SimLauncher RL: sim node + mask tracker + learner + actor as four ROS 2 processes under the supervisor
   (``configs/stacks/pick_place_sim.yaml``, the recipe's agent settings, with this run's paths and budget).
5. Evaluation trials: the learner's final agent and the BC alone on the 20 evaluation scenes of issue 9's
   tables, acting deterministically (``simlauncher experiment eval-learner``, ``pretrain eval``).
6. Results: ``runs/demo/results.json`` and ``runs/demo/learning_curve.png``.

Every stage is skipped when its output exists, so a rerun resumes.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import sys
import time
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
SHIPPED = REPO / "artifacts"


def _parse(argv):
    p = argparse.ArgumentParser(prog="simlauncher demo", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="pick_place", help="task (the demo stacks exist for pick_place)")
    p.add_argument("--run-dir", default="runs/demo", help="where artifacts, bags, checkpoints and results go")
    p.add_argument("--sim-demos", type=int, default=100,
                   help="scripted-expert sim demos for D_sim (100: the recipe's D_sim; paper: hundreds)")
    p.add_argument("--bc-export", default="",
                   help="the launch BC export (default: artifacts/TASK/launch_bc_policy.rec, the shipped launch BC "
                        "of the task's recipe)")
    p.add_argument("--train-bc", action="store_true", help="train a BC on D_sim here instead of using --bc-export")
    p.add_argument("--bc-steps", type=int, default=1500, help="BC gradient steps with --train-bc")
    p.add_argument("--bc-seed", type=int, default=1, help="BC training seed with --train-bc (the launch BC's: 1)")
    p.add_argument("--real-rollouts", type=int, default=20, help="successful BC rollouts kept as D_real (paper: 20)")
    p.add_argument("--rl-steps", type=int, default=5000,
                   help="env steps of the SimLauncher run (5000: the step by which every seed of the recipe had "
                        "a 100 %% evaluation; issue 9's budget is 15000)")
    p.add_argument("--rl-episodes", type=int, default=0,
                   help="also stop after this many RL episodes of this session (0: no cap)")
    p.add_argument("--eval-trials", type=int, default=20,
                   help="evaluation episodes for the final agent and the BC alone (0: skip)")
    p.add_argument("--learner-param", action="append", default=[], metavar="NAME=VALUE",
                   help="a learner node parameter for the RL stage, over the stack's (repeatable), e.g. "
                        "offline_updates=0 to skip the warm start's offline updates")
    p.add_argument("--image-size", type=int, default=64, help="rendered camera resolution")
    p.add_argument("--prepare-only", action="store_true", help="build the artifacts, do not start RL")
    p.add_argument("--fresh", action="store_true", help="delete run-dir first")
    args = p.parse_args(argv)
    args.learner_params = _params(args.learner_param)  # checked before any stage runs
    return args


def _say(msg: str) -> None:
    print(f"\033[1m[demo]\033[0m {msg}", flush=True)


def stage_sim_demos(a, art: Path) -> Path:
    from simlauncher.pretrain.collect import CollectConfig, RenderConfig, collect_demos, render_demos

    states, bags = art / "sim_states", art / "sim_demos"
    if len(list(bags.glob("ep_*"))) >= a.sim_demos:
        _say(f"D_sim: {bags} exists, skipping")
        return bags
    _say(f"D_sim: {a.sim_demos} scripted-expert demos in the twin profile (state bags, then post-rendered)")
    collect_demos(CollectConfig(task=a.task, profile="twin", source="expert", episodes=a.sim_demos), states)
    render_demos(RenderConfig(task=a.task, profile="twin", image_size=a.image_size), [states], bags)
    return bags


def stage_bc(a, art: Path, sim_demos: Path) -> Path:
    """The launch BC: a copy of ``--bc-export`` under the run, or a BC trained on D_sim with ``--train-bc``."""
    if a.train_bc:
        return _train_bc(a, art / "bc_trained", sim_demos)
    src = Path(a.bc_export or SHIPPED / a.task / "launch_bc_policy.rec")
    export = art / "bc" / "bc_policy.rec"
    if not src.is_file():
        raise SystemExit(f"BC export {src} does not exist; pass --bc-export PATH (a `pretrain bc` run's "
                         "bc_policy.rec) or --train-bc to train one on D_sim")
    if export.exists():
        if export.read_bytes() != src.read_bytes():
            # D_real and the RL run below were made with the export already here: mixing BCs would be silent
            raise SystemExit(f"{export} is not {src} (a run dir made with another BC); use --fresh or another "
                             "--run-dir")
        _say(f"BC: {export} exists (= {src}), skipping")
        return export
    export.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy(src, export)
    _say(f"BC: using the export {src} (artifacts/README.md has the commands that regenerate the shipped ones; "
         "--train-bc trains one here instead)")
    return export


def _train_bc(a, run_dir: Path, sim_demos: Path) -> Path:
    from simlauncher.pretrain.bc import BCConfig, train_bc

    export = run_dir / "bc_policy.rec"
    if export.exists():
        _say(f"BC: {export} exists, skipping")
        return export
    _say(f"BC: training {a.bc_steps} steps (seed {a.bc_seed}) on {sim_demos} (frozen later as the RL encoder)")
    train_bc(BCConfig(task=a.task, steps=a.bc_steps, seed=a.bc_seed), [sim_demos], run_dir)
    return export


def _stack(template: str, overrides: dict[str, dict], out: Path) -> Path:
    """The stack YAML shipped in configs/stacks with this run's paths and sizes."""
    data = yaml.safe_load((REPO / "configs" / "stacks" / template).read_text())
    for node in data["nodes"]:
        node.setdefault("params", {}).update(overrides.get(node["name"], {}))
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(yaml.safe_dump(data, sort_keys=False))
    return out


def _params(items: list[str]) -> dict:
    """``NAME=VALUE`` strings → a node's parameters, each value read as YAML (numbers, booleans, strings)."""
    from dataclasses import fields

    from learner_node.config import LearnerConfig

    known, out = {f.name for f in fields(LearnerConfig)}, {}
    for item in items:
        name, sep, value = (x.strip() for x in item.partition("="))
        if not sep or name not in known:
            raise SystemExit(f"--learner-param {item!r}: expected NAME=VALUE with NAME a learner parameter "
                             f"({', '.join(sorted(known))})")
        out[name] = yaml.safe_load(value)
    return out


def _run_stack(path: Path) -> int:
    """Run a stack like ``simlauncher up``: Ctrl-C / SIGTERM stop every node cleanly (checkpoint, bags)."""
    import signal

    from simlauncher.supervisor import Supervisor, load_stack

    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("ROS_DOMAIN_ID", str(40 + os.getpid() % 50))
    sup = Supervisor(load_stack(path))
    old = {sig: signal.signal(sig, sup.request_stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        outcome = sup.run()
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
    if sup.stop_requested:  # Ctrl-C: the nodes are down cleanly; do not start the next stage
        raise KeyboardInterrupt
    return outcome.exit_code


def stage_real_demos(a, run: Path, art: Path, bc: Path) -> Path:
    out = art / "real_demos"
    have = len(list((out / "bags").glob("ep_*")))
    if have >= a.real_rollouts:
        _say(f"D_real: {have} successful rollouts in {out / 'bags'}, skipping")
        return out / "bags"
    _say(f"D_real: BC rollouts on the robot (sim, real profile) until {a.real_rollouts} succeed — ROS stack")
    sim = {"image_size": a.image_size}
    stack = _stack(f"{a.task}_collect.yaml", {"sim": sim, "actor": {
        "bc_policy": str(bc), "run_dir": str(out), "collect_successes": a.real_rollouts - have,
        "max_episodes": 6 * a.real_rollouts}}, run / "stacks" / "collect.yaml")
    rc = _run_stack(stack)
    got = len(list((out / "bags").glob("ep_*")))
    if rc != 0 or got == 0:
        raise SystemExit(f"D_real collection failed (exit {rc}, {got} successes); see the log above")
    if got < a.real_rollouts:
        _say(f"D_real: only {got}/{a.real_rollouts} successes within the episode cap; continuing with them")
    return out / "bags"


def stage_rl(a, run: Path, bc: Path, sim_demos: Path, real_demos: Path) -> Path:
    from learner_node.checkpoint import checkpoint_state

    out = run / "rl"
    done = (checkpoint_state(out / "learner") or {}).get("env_steps", 0)
    if done >= a.rl_steps:
        _say(f"RL: {out} has finished ({done} env steps), skipping")
        return out
    steps = a.rl_steps - done  # an interrupted run resumes from the learner's checkpoint for the steps left
    _say(f"RL: SimLauncher for {steps} env steps{f' (resumed at {done})' if done else ''} — sim + mask tracker + "
         "learner + actor as ROS 2 processes")
    stack = _stack(f"{a.task}_sim.yaml", {
        "sim": {"image_size": a.image_size},
        "learner": {"bc_policy": str(bc), "sim_demos": str(sim_demos), "real_demos": str(real_demos),
                    "run_dir": str(out / "learner"), **a.learner_params},
        "actor": {"bc_policy": str(bc), "run_dir": str(out / "actor"), "max_env_steps": steps,
                  "max_episodes": a.rl_episodes},
    }, run / "stacks" / "rl.yaml")
    rc = _run_stack(stack)
    if rc != 0:
        raise SystemExit(f"the RL stack stopped with exit code {rc}; see the log above")
    return out


def _has_result(path: Path, **fields) -> bool:
    """``path`` holds an evaluation with these field values (an earlier one counts only for the same agent and
    trial count: a resumed RL stage trains further)."""
    old = json.loads(path.read_text()) if path.exists() else {}
    return all(old.get(k) == v for k, v in fields.items())


def stage_eval(a, run: Path, bc: Path, rl: Path) -> dict:
    """Evaluation trials on issue 9's 20 scenes: the final agent, and the launch BC alone on the same scenes."""
    from learner_node.checkpoint import checkpoint_state
    from simlauncher.experiments.learner_eval import LearnerEvalConfig, evaluate_learner
    from simlauncher.pretrain.evaluate import EvalConfig, evaluate

    bc_path, agent_path = run / "eval_bc.json", run / "eval_agent.json"
    if not _has_result(bc_path, episodes=a.eval_trials):
        _say(f"evaluation: the BC alone, {a.eval_trials} trials in the real profile")
        evaluate(EvalConfig(policy=str(bc), task=a.task, profile="real", episodes=a.eval_trials,
                            image_size=a.image_size), bc_path)
    steps = (checkpoint_state(rl / "learner") or {}).get("env_steps")
    if not _has_result(agent_path, trials=a.eval_trials, env_steps=steps):
        _say(f"evaluation: the final agent ({steps} env steps), {a.eval_trials} trials in the real profile")
        evaluate_learner(LearnerEvalConfig(learner=str(rl / "learner"), trials=a.eval_trials,
                                           image_size=a.image_size), agent_path)
    return {"bc": json.loads(bc_path.read_text()), "agent": json.loads(agent_path.read_text())}


def _episodes(csv_path: Path, window: int = 20) -> list[dict]:
    """The actor's episodes.csv rows over all its sessions: each session (a resumed run) counts its env steps
    and its running success from scratch, so both are recomputed here over the whole run."""
    rows = list(csv.DictReader(open(csv_path))) if csv_path.exists() else []
    offset = last = 0
    for i, r in enumerate(rows):
        steps = int(r["env_steps"])
        if steps + offset < last:  # a new actor session
            offset = last
        last = r["env_steps"] = steps + offset
        recent = rows[max(0, i + 1 - window):i + 1]
        r["success_rate_20"] = sum(int(x["success"]) for x in recent) / len(recent)
    return rows


def write_results(run: Path, art: Path, evals: dict) -> dict:
    """``results.json`` and ``learning_curve.png`` from the actor's CSVs and the evaluation JSONs."""
    rl = _episodes(run / "rl" / "actor" / "episodes.csv")
    collect = _episodes(art / "real_demos" / "episodes.csv")
    res = {"dreal_yield": round(sum(int(r["success"]) for r in collect) / max(1, len(collect)), 3),
           "dreal_rollouts": len(collect),
           "rl_episodes": len(rl), "rl_env_steps": rl[-1]["env_steps"] if rl else 0,
           "rl_training_successes": sum(int(r["success"]) for r in rl),
           "rl_training_success_last_20": float(rl[-1]["success_rate_20"]) if rl else 0.0}
    for name, ev in evals.items():
        res[f"eval_{name}_success"] = ev["success_rate"]
    _plot(run / "learning_curve.png", rl, res, evals)
    (run / "results.json").write_text(json.dumps(res, indent=1))
    return res


def _plot(path: Path, rl: list[dict], res: dict, evals: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    if rl:
        ax.plot([r["env_steps"] for r in rl], [float(r["success_rate_20"]) for r in rl],
                label="training episodes (running avg of 20; proposal sampled, gripper ε)")
    ax.axhline(res["dreal_yield"], color="grey", ls=":", label=f"BC's D_real yield ({res['dreal_yield']:.0%})")
    if "bc" in evals:
        ax.axhline(evals["bc"]["success_rate"], color="grey", ls="--",
                   label=f"BC alone, evaluation ({evals['bc']['success_rate']:.0%})")
    if "agent" in evals and rl:
        ax.plot([res["rl_env_steps"]], [evals["agent"]["success_rate"]], "o", color="C3",
                label=f"final agent, evaluation ({evals['agent']['success_rate']:.0%})")
    ax.set(xlabel="env steps (10 Hz)", ylabel="success rate", ylim=(-0.02, 1.05),
           title="SimLauncher over ROS, Pick and Place, real profile")
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str]) -> int:
    try:
        return _main(argv)
    except KeyboardInterrupt:
        _say("stopped (Ctrl-C); rerun the same command to resume — finished stages are skipped")
        return 130


def _main(argv: list[str]) -> int:
    a = _parse(argv)
    os.environ.setdefault("MUJOCO_GL", "egl")
    run = Path(a.run_dir)
    if a.fresh:
        shutil.rmtree(run, ignore_errors=True)
    art = run / "artifacts" / a.task
    t0 = time.monotonic()
    sim_demos = stage_sim_demos(a, art)
    bc = stage_bc(a, art, sim_demos)
    real_demos = stage_real_demos(a, run, art, bc)
    if a.prepare_only:
        _say(f"artifacts ready under {art} ({time.monotonic() - t0:.0f} s)")
        return 0
    rl = stage_rl(a, run, bc, sim_demos, real_demos)
    evals = stage_eval(a, run, bc, rl) if a.eval_trials > 0 else {}
    res = write_results(run, art, evals)
    _say(f"done in {time.monotonic() - t0:.0f} s: " + ", ".join(f"{k}={v}" for k, v in res.items()))
    _say(f"results: {run / 'results.json'}, curve: {run / 'learning_curve.png'}, bags: {run / 'rl' / 'actor' / 'bags'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
