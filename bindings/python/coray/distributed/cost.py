"""The cost model that chooses tile sizes and projects run times to more workers.

A task of p pixels costs its worker

    t(p) = task_overhead + p * seconds_per_pixel

(task_overhead: scheduling, the task's message, unpickling, the result's way back,
measured with tasks that do nothing; seconds_per_pixel: 64 x 64 windows of the frame
spread over it, rendered on one worker). The client receives every result and writes it into
the framebuffer, 16 bytes a pixel at client_bytes_per_second, once whatever the tiles.
A frame of n tiles of side s on w workers runs in waves of w tasks:

    makespan(s, w) = ceil(n / w) * t(s^2) + pixels * 16 / client_bytes_per_second

Small tiles pay the overhead n times; large ones leave workers idle in the last wave.
:meth:`CostModel.choose_tile` takes the multiple of 64 (the renderer's tile grid, so
that no tile is cut) with the smallest makespan, the larger on a tie.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

GRID = 64            # the renderer's tile grid: windows on it cost nothing extra
BYTES_PER_PIXEL = 16  # RGBA float32


@dataclass(frozen=True)
class CostModel:
    """Measured inputs of the model (see the module comment)."""

    seconds_per_pixel: float
    task_overhead: float
    client_bytes_per_second: float = math.inf

    def task_seconds(self, pixels: float) -> float:
        return self.task_overhead + pixels * self.seconds_per_pixel

    def tiles(self, width: int, height: int, tile: int) -> int:
        return math.ceil(width / tile) * math.ceil(height / tile)

    def makespan(self, width: int, height: int, tile: int, workers: int) -> float:
        """Seconds for a width x height frame in tiles of tile x tile on workers."""
        n = self.tiles(width, height, tile)
        area = min(tile, width) * min(tile, height)
        receive = width * height * BYTES_PER_PIXEL / self.client_bytes_per_second
        return math.ceil(n / max(1, workers)) * self.task_seconds(area) + receive

    def choose_tile(self, width: int, height: int, workers: int) -> int:
        """The tile side (a multiple of 64) with the smallest makespan."""
        largest = GRID * math.ceil(max(width, height) / GRID)
        best, best_time = GRID, math.inf
        for side in range(GRID, largest + 1, GRID):
            t = self.makespan(width, height, side, workers)
            if t <= best_time * (1 + 1e-9):
                best, best_time = side, t
        return best

    def projection(self, width: int, height: int, workers: int) -> dict[str, Any]:
        """The chosen tile, tile count, makespan and speedup over one worker (one
        whole-frame task) for a frame on `workers` workers, with the model's inputs."""
        tile = self.choose_tile(width, height, workers)
        seconds = self.makespan(width, height, tile, workers)
        one = self.makespan(width, height, GRID * math.ceil(max(width, height) / GRID), 1)
        return {"workers": workers, "width": width, "height": height, "tile": tile,
                "tiles": self.tiles(width, height, tile), "seconds": seconds, "speedup": one / seconds,
                **asdict(self)}
