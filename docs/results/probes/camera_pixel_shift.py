"""How far does a camera offset move the workspace in the image? Pixel shift of the cameras' look-at point
(the workspace centre, sim_node.mjcf.CAMERAS) under the `real` offsets (each camera, and its position and rotation
apart), against the distribution of shifts the rendered demos saw (uniform jitter, ±POS m / ±DEG° per axis).

    .venv/bin/python docs/results/probes/camera_pixel_shift.py [POS_M DEG]     # default 0.02 2 (the cam2 rendering)

64 px images, fovy 55° (the MJCF's). Offsets are applied as the env applies them: position added in the world
frame, rotation multiplied onto the camera quaternion (SimLauncherEnv._randomise_cameras).
"""
import sys

import mujoco
import numpy as np
import yaml
from camera_offsets import BASE  # the profile the offsets come from (this directory)

from sim_node.mjcf import CAMERAS, look_at_xyaxes

SIZE, FOVY = 64, 55.0


def _base_quat(cam: str) -> np.ndarray:
    x, y = np.split(np.asarray(look_at_xyaxes(*CAMERAS[cam]), float), 2)
    mat = np.stack([x, y, np.cross(x, y)], axis=1)  # columns: camera axes in the world frame
    q = np.empty(4)
    mujoco.mju_mat2Quat(q, mat.ravel())
    return q


def pixel(cam: str, pos_off, euler_deg) -> np.ndarray:
    """Pixel (u, v) of the camera's nominal look-at point with the given offset."""
    q = _base_quat(cam)
    qo = np.empty(4)
    mujoco.mju_euler2Quat(qo, np.deg2rad(euler_deg), "xyz")
    mujoco.mju_mulQuat(q, q.copy(), qo)
    mat = np.empty(9)
    mujoco.mju_quat2Mat(mat, q)
    r = mat.reshape(3, 3)
    p = np.asarray(CAMERAS[cam][0]) + np.asarray(pos_off, float)
    xc = r.T @ (np.asarray(CAMERAS[cam][1]) - p)  # camera frame: looks along -z
    f = SIZE / 2 / np.tan(np.deg2rad(FOVY) / 2)
    return np.array([f * xc[0] / -xc[2], -f * xc[1] / -xc[2]])


def shift(cam: str, pos_off, euler_deg) -> float:
    return float(np.linalg.norm(pixel(cam, pos_off, euler_deg) - pixel(cam, [0, 0, 0], [0, 0, 0])))


def main(pos_m: float, deg: float) -> None:
    offs = yaml.safe_load(BASE.read_text())["camera_offsets"]
    rng = np.random.default_rng(0)
    for cam, o in offs.items():
        train = np.array([shift(cam, rng.uniform(-pos_m, pos_m, 3), rng.uniform(-deg, deg, 3)) for _ in range(5000)])
        real = shift(cam, o["pos"], o["euler_deg"])
        pos_only, rot_only = shift(cam, o["pos"], [0, 0, 0]), shift(cam, [0, 0, 0], o["euler_deg"])
        print(f"{cam}: real offset moves the workspace centre {real:.1f} px (position alone {pos_only:.1f}, rotation "
              f"alone {rot_only:.1f}); rendered jitter ±{pos_m} m/±{deg}°: median {np.median(train):.1f} px, "
              f"90th pct {np.quantile(train, 0.9):.1f}, real offset at the {100 * np.mean(train < real):.0f}th percentile")


if __name__ == "__main__":
    main(*(float(a) for a in sys.argv[1:3])) if len(sys.argv) > 2 else main(0.02, 2.0)
