"""``pretrain bc``: visuomotor behaviour cloning from MCAP demo bags, and its export for RL.

Policy: the project's ``ImageEncoder`` (64² input, one trunk per camera) → features ‖ proprio →
``simlauncher.nn.heads.BCHead`` (continuous mean, tanh-squashed; gripper logits over {-1, 0, +1}).
Loss: MSE on the tanh mean + 3-class cross-entropy on the gripper (paper §III-B: BC on masked RGB and
proprio). Augmentation (``simlauncher.nn.augment``): random shift and colour jitter, batched.
Export: ``simlauncher.rl.bc_io.save_bc_export`` (one non-pickle record file, encoder + head arrays +
config), the file RL loads frozen; :func:`load_bc_policy` is the loader this module owns.
"""
from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from simlauncher.nn.augment import AugmentConfig, Augmenter
from simlauncher.nn.encoder import EncoderConfig, ImageEncoder
from simlauncher.nn.heads import BCHead, BCPolicy, gripper_index
from simlauncher.pretrain.runs import RunDir, checkpoint_file, saved_checkpoint_steps
from simlauncher.pretrain.storage import StorageError, load_arrays, save_arrays
from simlauncher.task_spec import TaskSpec, get_task

CKPT_KIND = "bc checkpoint"
EXPORT_NAME = "bc_policy.rec"


@dataclass(frozen=True)
class BCConfig:
    """One BC training run."""

    task: str = "pick_place"
    """Task id; every bag must belong to it."""
    steps: int = 2000
    """Gradient steps."""
    batch_size: int = 64
    """Minibatch size (64: ~4x the steps/s of 256 on the 2-core CPU, DESIGN.md §4)."""
    lr: float = 3e-4
    """Adam learning rate."""
    weight_decay: float = 1e-4
    """AdamW weight decay."""
    gripper_weight: float = 1.0
    """Weight of the gripper cross-entropy against the continuous MSE."""
    head_hidden: tuple[int, ...] = (256, 256)
    """BCHead hidden sizes."""
    feature_dim: int = 128
    """Encoder features per camera."""
    input_size: int = 64
    """Encoder resolution (frames are resized once at load time)."""
    augment: AugmentConfig = field(default_factory=AugmentConfig)
    """Random shift + colour jitter."""
    seed: int = 0
    """torch seed (init, batches, augmentation)."""
    checkpoint_every: int = 500
    """Steps between checkpoints / log points written to the run directory."""
    log_every: int = 50
    """Steps between log points."""
    max_demos: int = 0
    """Use only the first N bags (sorted by path); 0 = all."""
    init_from: str = ""
    """Start from this BC run's weights (its run dir: latest checkpoint; or one checkpoint file) and train ``steps``
    more (DAgger: fine-tune the student on the aggregated data). Empty: random init."""
    init_optimizer: bool = False
    """With ``init_from``, also take that checkpoint's optimiser state (Adam's moments), so training goes on as the
    old run would have with the new data. False: a fresh optimiser, whose first steps move every weight by about
    the learning rate (Adam's first update is ±lr wherever the gradient is not zero)."""


@dataclass
class DemoDataset:
    """Every (observation, action) pair of a set of bags, images already at the encoder resolution."""

    images: torch.Tensor
    """uint8[N, C, S, S, 3]."""
    proprio: torch.Tensor
    """float32[N, P]."""
    actions: torch.Tensor
    """float32[N, A]."""
    episodes: int
    """Bags read."""
    successes: int
    """Bags whose episode succeeded."""


def _resize(frames: np.ndarray, size: int) -> np.ndarray:
    """uint8[T, H, W, 3] → uint8[T, size, size, 3] with the encoder's own resize (bilinear, antialias)."""
    if frames.shape[1:3] == (size, size):
        return frames
    x = torch.from_numpy(frames).permute(0, 3, 1, 2).float()
    x = F.interpolate(x, size=(size, size), mode="bilinear", align_corners=False, antialias=True)
    return x.round().clamp(0, 255).to(torch.uint8).permute(0, 2, 3, 1).numpy()


def load_demo_dataset(sources, task: TaskSpec, input_size: int = 64, max_demos: int = 0) -> DemoDataset:
    """Read rendered bags (paths, folders, globs). A bad bag raises ``BagError`` naming it and the problem."""
    from msgs_py.bag_io import find_bags, read_episode_bag
    from msgs_py.errors import decode_error

    bags = find_bags(sources)
    if max_demos:
        bags = bags[:max_demos]
    if not bags:
        raise FileNotFoundError(f"no episode bags under {sources}; run `simlauncher pretrain render` first")
    imgs, props, acts, successes = [], [], [], 0
    for path in bags:
        ep = read_episode_bag(path, task, require_images=True)
        if list(ep.meta.get("cameras", task.cameras)) != list(task.cameras):
            raise decode_error("bad_bag", f"bag {path}: cameras {ep.meta.get('cameras')} differ from task {task.name!r} {list(task.cameras)}")
        T = ep.num_steps
        imgs.append(np.stack([_resize(ep.images[c][:T], input_size) for c in task.cameras], axis=1))
        props.append(ep.proprio[:T])
        acts.append(ep.actions)
        successes += int(ep.success)
    return DemoDataset(torch.from_numpy(np.concatenate(imgs)), torch.from_numpy(np.concatenate(props)),
                       torch.from_numpy(np.concatenate(acts)), len(bags), successes)


class VisuomotorBC(torch.nn.Module):
    """Encoder + BCHead trained end to end."""

    def __init__(self, task: TaskSpec, cfg: BCConfig):
        super().__init__()
        self.task = task
        self.encoder = ImageEncoder(EncoderConfig(num_cameras=len(task.cameras), input_size=cfg.input_size, feature_dim=cfg.feature_dim))
        self.head = BCHead(self.encoder.out_dim + task.proprio_dim, task, tuple(cfg.head_hidden))

    def forward(self, x_pre: torch.Tensor, proprio: torch.Tensor):
        return self.head(torch.cat([self.encoder(x_pre, preprocessed=True), proprio], dim=1))

    def loss(self, x_pre, proprio, actions, gripper_weight: float) -> tuple[torch.Tensor, dict]:
        mean, logits = self(x_pre, proprio)
        mse = F.mse_loss(mean, actions[:, : self.task.continuous_dim])
        stats = {"mse": float(mse.detach())}
        loss = mse
        if logits is not None:
            target = gripper_index(actions[:, self.task.continuous_dim])
            ce = F.cross_entropy(logits, target)
            loss = loss + gripper_weight * ce
            stats["gripper_ce"] = float(ce.detach())
            stats["gripper_acc"] = float((logits.argmax(-1) == target).float().mean())
        stats["loss"] = float(loss.detach())
        return loss, stats


def _checkpoint(model: VisuomotorBC, opt, step: int) -> tuple[dict, dict]:
    from simlauncher.rl.arrays import module_arrays, optimizer_arrays

    return {**module_arrays("model.", model), **optimizer_arrays("opt.", opt)}, {"step": step, "task": model.task.name}


def _restore(path: Path, model: VisuomotorBC, opt=None) -> int:
    """Load a training checkpoint into ``model`` (and ``opt``, when resuming); returns its step."""
    from simlauncher.rl.arrays import load_module_arrays, load_optimizer_arrays

    arrays, meta = load_arrays(path, expect_kind=CKPT_KIND)
    load_module_arrays("model.", model, {k: v for k, v in arrays.items() if k.startswith("model.")})
    if opt is not None:
        load_optimizer_arrays("opt.", opt, {k: v for k, v in arrays.items() if k.startswith("opt.")})
    return int(meta["step"])


def _init_checkpoint(path: Path) -> Path:
    """``init_from``'s checkpoint: the file itself, or a run dir's latest; a clear error when there is none."""
    if path.is_file():
        return path
    steps = saved_checkpoint_steps(path) if path.is_dir() else []
    if not steps:
        raise FileNotFoundError(f"init_from {path}: no BC training checkpoint there; give a `pretrain bc` run dir "
                                "or one of its checkpoints/ckpt_*.rec files")
    return checkpoint_file(path, max(steps))


def train_bc(cfg: BCConfig, sources, run_dir: str | Path, resume: bool = True, progress: bool = True) -> dict:
    """Train (or resume) BC on the bags in ``sources``; writes ``run_dir/bc_policy.rec`` and returns metrics."""
    from tqdm import tqdm

    torch.set_num_threads(1)
    torch.manual_seed(cfg.seed)
    task = get_task(cfg.task)
    run = RunDir(run_dir, cfg, "bc", resume=resume)
    data = load_demo_dataset(sources, task, cfg.input_size, cfg.max_demos)
    model = VisuomotorBC(task, cfg)
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    step = 0
    ckpt = run.latest_checkpoint() if resume else None
    if ckpt is not None:
        step = _restore(ckpt, model, opt)
        run.truncate_log(step)
    elif cfg.init_from:
        # this run counts its own steps; the optimiser's own step count comes along with its moments
        _restore(_init_checkpoint(Path(cfg.init_from)), model, opt if cfg.init_optimizer else None)
    aug = Augmenter(cfg.augment, seed=cfg.seed + step)
    gen = torch.Generator().manual_seed(cfg.seed + step)
    n = data.images.shape[0]
    t0, s0, stats = time.time(), step, {}
    bar = tqdm(total=cfg.steps, initial=step, desc=f"bc {cfg.task} ({data.episodes} demos, {n} pairs)", disable=not progress)
    model.train()
    while step < cfg.steps:
        idx = torch.randint(0, n, (min(cfg.batch_size, n),), generator=gen)
        x = aug(model.encoder.preprocess(data.images[idx]))
        loss, stats = model.loss(x, data.proprio[idx], data.actions[idx], cfg.gripper_weight)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        step += 1
        bar.update(1)
        if step % cfg.log_every == 0 or step == cfg.steps:
            run.log(step, **stats, steps_per_s=(step - s0) / max(time.time() - t0, 1e-9))
            bar.set_postfix(loss=f"{stats['loss']:.4f}")
        if step % cfg.checkpoint_every == 0 or step == cfg.steps:
            arrays, meta = _checkpoint(model, opt, step)
            save_arrays(run.checkpoint_path(step), CKPT_KIND, arrays, meta)
            run.plot(f"BC — {cfg.task}")
    bar.close()
    export = _export(run.path / EXPORT_NAME, model, cfg, step, demos=data.episodes, pairs=int(n))
    return {"steps": step, "demos": data.episodes, "pairs": int(n), "export": str(export), **stats,
            "steps_per_s": (step - s0) / max(time.time() - t0, 1e-9)}


def _export(path: Path, model: VisuomotorBC, cfg: BCConfig, step: int, **meta) -> Path:
    """Write ``model`` as the BC export RL loads (encoder + head + the BC config and ``meta``)."""
    from simlauncher.rl.bc_io import save_bc_export

    return save_bc_export(path, model.encoder, model.head, model.task,
                          {"bc_config": json_safe(dataclasses.asdict(cfg)), **meta, "steps": step})


def _config_from_run(run_dir: Path) -> BCConfig:
    """The BCConfig a run directory's config.json holds (as ``RunDir`` wrote it: tuples as lists)."""
    import json

    path = run_dir / "config.json"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: not a BC run directory (no config.json)")
    c = json.loads(path.read_text())["config"]
    return BCConfig(**{**c, "augment": AugmentConfig(**c["augment"]), "head_hidden": tuple(c["head_hidden"])})


def _checkpoint_model(run_dir: Path, cfg: BCConfig, step: int) -> VisuomotorBC:
    """The model of the checkpoint at ``step`` of a BC run directory (a clear error when there is none)."""
    ckpt = checkpoint_file(run_dir, step)
    if not ckpt.is_file():
        have = saved_checkpoint_steps(run_dir)
        raise FileNotFoundError(f"{ckpt}: no checkpoint at step {step}; the run has steps {have or 'none'}")
    model = VisuomotorBC(get_task(cfg.task), cfg)
    _restore(ckpt, model)   # weights only: an export needs no optimiser state
    return model


def export_bc_checkpoint(run_dir: str | Path, step: int | Sequence[int], out: str | Path) -> Path:
    """Export the checkpoint of ``step`` in a BC run directory (an intermediate point of a longer run) the way
    the run's own final export is written; the meta records where it came from (demo counts are not known here).

    Several steps export the mean of those checkpoints' weights: tail averaging of the constant-learning-rate
    iterates (Polyak & Juditsky 1992; SWA, Izmailov et al. 2018), which damps the checkpoint-to-checkpoint
    swings of a BC trained at a fixed rate. The model has no batch-norm statistics to recompute (LayerNorm only)."""
    run_dir = Path(run_dir)
    cfg = _config_from_run(run_dir)
    steps = [int(step)] if isinstance(step, (int, np.integer)) else sorted({int(s) for s in step})
    if not steps:
        raise ValueError(f"{run_dir}: no checkpoint steps given to export")
    model = _checkpoint_model(run_dir, cfg, steps[0])
    if len(steps) > 1:
        states = [model.state_dict()] + [_checkpoint_model(run_dir, cfg, s).state_dict() for s in steps[1:]]
        model.load_state_dict({k: torch.stack([st[k].float() for st in states]).mean(0).to(v.dtype)
                               for k, v in states[0].items()})
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    meta = {"averaged_steps": steps} if len(steps) > 1 else {}
    return _export(out, model, cfg, steps[-1], exported_from=str(run_dir), **meta)


def json_safe(d):
    import json

    return json.loads(json.dumps(d))


def load_bc_policy(path: str | Path, task: str | TaskSpec | None = None) -> tuple[ImageEncoder, BCPolicy]:
    """The loader RL uses: (frozen encoder, deterministic BC policy on encoder features ‖ proprio).

    ``path`` is an export file or a BC run directory; the task defaults to the one in the export."""
    from simlauncher.rl.bc_io import BC_EXPORT_KIND, load_bc_export

    path = Path(path)
    if path.is_dir():
        path = path / EXPORT_NAME
    if task is None:
        _, meta = load_arrays(path, expect_kind=BC_EXPORT_KIND)
        task = meta.get("task")
        if not task:
            raise StorageError(f"{path}: BC export has no 'task' in its metadata")
    return load_bc_export(path, get_task(task) if isinstance(task, str) else task)


class BCActor:
    """Observation dict → env action with a loaded BC export (images masked by the caller)."""

    def __init__(self, path: str | Path, task: str):
        self.task = get_task(task)
        self.encoder, self.policy = load_bc_policy(path, self.task)
        self.encoder.eval()

    @torch.no_grad()
    def act(self, obs: dict) -> np.ndarray:
        imgs = torch.from_numpy(np.stack([obs["images"][c] for c in self.task.cameras])[None])
        feats = self.encoder(imgs)
        state = torch.cat([feats, torch.from_numpy(np.asarray(obs["proprio"], np.float32))[None]], dim=1)
        return self.policy.act(state.numpy())[0]
