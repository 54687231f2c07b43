"""Env factories that evaluate a BC policy under *random* camera poses (the rendering's own jitter ranges).

Question (docs/results.md, Table II): the 1000-demo BC rendered with ±2 cm / ±2° camera jitter still fails under
the `real` profile's fixed offsets (1.0-1.5 cm, 1.0-1.5°), which lie inside that range. Is it that one offset, or
does the policy fail under any camera pose it was trained on but the centre?

    PYTHONPATH=docs/results/probes .venv/bin/python -m simlauncher.cli pretrain eval --policy runs/t2/bc_sim1000_cam2 \\
        --task pick_place --profile twin --episodes 20 --image-size 64 --env-factory jittered_cameras:jitter_2cm_2deg
"""
from sim_node.env import SimLauncherEnv


def _jittered(pos_m: float, deg: float):
    def factory(task: str, profile: str = "twin", image_size: int = 128, render: bool = True, camera_jitter=None,
                seed: int | None = None):
        return SimLauncherEnv(task, profile=profile, image_size=image_size, render=render,
                              camera_jitter=(pos_m, deg), seed=seed)
    return factory


jitter_2cm_2deg = _jittered(0.02, 2.0)  # the cam2 rendering's range
jitter_1cm_2deg = _jittered(0.01, 2.0)  # pretrain render's default range
