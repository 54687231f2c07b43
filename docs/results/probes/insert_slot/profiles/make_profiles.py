"""Write this directory's profiles (nineteenth round, issue 9) from sim_node/profiles/{twin,real}.yaml: the twin
with one part of the `real` profile swapped in (the reality-gap decomposition), `real` without its camera offsets,
and `twin_latency1`, the twin with one step of command latency that the latency demos were collected in (the same
profile as the diagnostic `twin_reallatency` under its own name).

    .venv/bin/python docs/results/probes/insert_slot/profiles/make_profiles.py
"""
import copy
from pathlib import Path

import yaml

from sim_node.profiles import PROFILE_DIR

HERE = Path(__file__).parent
SRC = PROFILE_DIR  # sim_node/profiles
twin, real = (yaml.safe_load((SRC / f"{n}.yaml").read_text()) for n in ("twin", "real"))


def variant(base: dict, name: str, **sections) -> dict:
    """A copy of ``base`` named ``name`` with the given top-level sections replaced."""
    d = copy.deepcopy(base)
    d["name"] = name
    d.update(copy.deepcopy(sections))
    return d


NO_IMAGE_NOISE = dict(real["noise"], image_std=twin["noise"]["image_std"])
DIAG = "(nineteenth round diagnostic)"
PROFILES = [
    (variant(real, "real_nocam", camera_offsets={}), f"`real` with its camera extrinsic offsets removed {DIAG}"),
    (variant(twin, "twin_realcam", camera_offsets=real["camera_offsets"]),
     f"`twin` with the `real` camera extrinsic offsets {DIAG}"),
    (variant(twin, "twin_realvisual", visual=real["visual"],
             noise=dict(twin["noise"], image_std=real["noise"]["image_std"])),
     f"`twin` with the `real` lighting, colours and pixel noise {DIAG}"),
    (variant(twin, "twin_realdynamics", physics=real["physics"], controller=real["controller"],
             latency_steps=real["latency_steps"], noise=NO_IMAGE_NOISE),
     f"`twin` with the `real` physics, controller gains, latency and action / proprio noise {DIAG}"),
    (variant(twin, "twin_reallatency", latency_steps=real["latency_steps"]),
     f"`twin` with the `real` command latency only {DIAG}"),
    (variant(twin, "twin_realcontroller", controller=real["controller"]),
     f"`twin` with the `real` impedance-controller gains only {DIAG}"),
    (variant(twin, "twin_realphysics", physics=real["physics"]),
     f"`twin` with the `real` friction, masses, arm damping and finger gain only {DIAG}"),
    (variant(twin, "twin_realnoise", noise=NO_IMAGE_NOISE), f"`twin` with the `real` action and proprio noise only {DIAG}"),
    (variant(twin, "twin_latency1", latency_steps=1),
     "`twin` with one control period of command latency (latency_steps 1): a measurable quantity a digital twin "
     "can model; nineteenth round"),
]
for profile, comment in PROFILES:
    (HERE / f"{profile['name']}.yaml").write_text(f"# {comment}\n" + yaml.safe_dump(profile, sort_keys=False))
    print(HERE / f"{profile['name']}.yaml")
