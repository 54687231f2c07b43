import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")
# The toy env module must be importable by name in spawn workers (they inherit sys.path).
sys.path.insert(0, str(Path(__file__).parent))

import pytest  # noqa: E402  (after the sys.path entry the toy env needs)

import toy_env  # noqa: E402

TOY = toy_env.CONFIG


@pytest.fixture(scope="module")
def demos(tmp_path_factory):
    """Four toy expert demos: ``states/`` (state bags) and ``bags/`` (rendered at 32², 2-pixel camera jitter)."""
    from simlauncher.pretrain.collect import CollectConfig, RenderConfig, collect_demos, render_demos

    root = tmp_path_factory.mktemp("demos")
    stats = collect_demos(CollectConfig(episodes=4, workers=1, expert_factory="toy_env:make_expert", **TOY), root / "states")
    assert stats["saved"] == 4
    r = render_demos(RenderConfig(image_size=32, jitter_pos_m=2, workers=2, **TOY), [root / "states"], root / "bags")
    assert r["rendered"] == 4 and r["frames"] > 0
    return root
