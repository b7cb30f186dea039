"""Software rendering with numpy alone: attitude, rotor speed, trajectory, landing mark.

Left: an attitude indicator (horizon by bank and pitch) and a rotor-speed gauge with its
safe band; right: plan and side views of the trajectory with the landing mark.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..dynamics import StateIdx as S
from .core import E

W, H = 480, 320
_SKY = np.array([70, 130, 200], dtype=np.uint8)
_GROUND = np.array([140, 95, 55], dtype=np.uint8)
_BG = np.array([25, 25, 30], dtype=np.uint8)
_YELLOW = np.array([250, 210, 40], dtype=np.uint8)
_WHITE = np.array([235, 235, 235], dtype=np.uint8)
_RED = np.array([230, 50, 50], dtype=np.uint8)
_GREEN = np.array([60, 200, 90], dtype=np.uint8)


class Renderer:
    """Draws frames of one env of a batch; ``show`` opens a matplotlib window (human)."""

    def __init__(self, task: str) -> None:
        self.task = task
        yy, xx = np.mgrid[0:H, 0:W]
        self.xx, self.yy = xx, yy
        self._fig: Any = None

    def _line(
        self,
        img: np.ndarray,
        x0: float,
        y0: float,
        x1: float,
        y1: float,
        colour: np.ndarray,
        width: int = 1,
    ) -> None:
        n = int(max(abs(x1 - x0), abs(y1 - y0))) + 2
        xs = np.linspace(x0, x1, n)
        ys = np.linspace(y0, y1, n)
        for dx in range(-(width // 2), width // 2 + 1):
            for dy in range(-(width // 2), width // 2 + 1):
                xi = np.clip(np.round(xs).astype(int) + dx, 0, W - 1)
                yi = np.clip(np.round(ys).astype(int) + dy, 0, H - 1)
                img[yi, xi] = colour

    def _polyline(self, img: np.ndarray, pts: np.ndarray, colour: np.ndarray) -> None:
        for k in range(len(pts) - 1):
            self._line(img, pts[k, 0], pts[k, 1], pts[k + 1, 0], pts[k + 1, 1], colour)

    def draw(self, batch: Any, i: int) -> np.ndarray:
        """An (H, W, 3) uint8 frame of env i."""
        x = batch.x[i]
        img = np.empty((H, W, 3), dtype=np.uint8)
        img[:] = _BG
        # attitude indicator
        cx, cy, r = 120.0, 130.0, 100.0
        dx, dy = self.xx - cx, self.yy - cy
        inside = dx**2 + dy**2 <= r**2
        phi, theta = x[S.PHI], x[S.THETA]
        # horizon: points with n . (p - c) > offset are ground; pitch shifts it (2 px/deg)
        nx, ny = math.sin(phi), math.cos(phi)
        offset = math.degrees(theta) * 2.0
        ground = (dx * nx + dy * ny) > -offset
        img[inside & ground] = _GROUND
        img[inside & ~ground] = _SKY
        self._line(img, cx - 40, cy, cx - 12, cy, _YELLOW, 3)
        self._line(img, cx + 12, cy, cx + 40, cy, _YELLOW, 3)
        self._line(img, cx - 3, cy, cx + 3, cy, _YELLOW, 3)
        # rotor-speed gauge: 0 .. 150 rad/s, safe band 90-110
        gx0, gx1, gy = 20.0, 220.0, 270.0
        span = gx1 - gx0
        img[int(gy) - 6 : int(gy) + 6, int(gx0) : int(gx1)] = (60, 60, 60)
        img[int(gy) - 6 : int(gy) + 6, int(gx0 + span * 90 / 150) : int(gx0 + span * 110 / 150)] = (
            _GREEN
        )
        frac = float(np.clip(x[S.OMEGA] / 150.0, 0.0, 1.0))
        self._line(img, gx0 + span * frac, gy - 12, gx0 + span * frac, gy + 12, _WHITE, 3)
        # trajectory: plan view (north up) and side view (distance along north, height)
        traj = np.array(batch.trajectories[i])
        mark = np.array([batch.ep[i, E.MARK_X], batch.ep[i, E.MARK_Y]])
        pts = np.vstack([traj[:, :2], mark[None, :]])
        lo, hi = pts.min(axis=0) - 20.0, pts.max(axis=0) + 20.0
        scale = 200.0 / max(float(np.max(hi - lo)), 1.0)

        def plan(p: np.ndarray) -> np.ndarray:
            return np.stack(
                [260 + (p[:, 1] - lo[1]) * scale, 150 - (p[:, 0] - lo[0]) * scale * 0.65], axis=1
            )

        self._polyline(img, plan(traj[:, :2]), _WHITE)
        m = plan(mark[None, :])[0]
        self._line(img, m[0] - 5, m[1] - 5, m[0] + 5, m[1] + 5, _RED, 2)
        self._line(img, m[0] - 5, m[1] + 5, m[0] + 5, m[1] - 5, _RED, 2)
        hmax = max(float(np.max(-traj[:, 2])), 10.0)
        side = np.stack(
            [260 + (traj[:, 0] - lo[0]) * scale, 305 - (-traj[:, 2]) / hmax * 120], axis=1
        )
        self._line(img, 255, 305, 475, 305, _GROUND, 2)
        self._polyline(img, side, _WHITE)
        mx = 260 + (mark[0] - lo[0]) * scale
        self._line(img, mx, 300, mx, 310, _RED, 2)
        return img

    def show(self, frame: np.ndarray) -> None:
        """Human mode: show the frame in a matplotlib window (needs the ``plot`` extra)."""
        import matplotlib.pyplot as plt

        if self._fig is None:
            plt.ion()
            self._fig, ax = plt.subplots()
            ax.axis("off")
            self._im = ax.imshow(frame)
        else:
            self._im.set_data(frame)
        self._fig.canvas.draw_idle()
        plt.pause(0.001)

    def close(self) -> None:
        if self._fig is not None:
            import matplotlib.pyplot as plt

            plt.close(self._fig)
            self._fig = None
