"""Videos of the final policy: the last online episode of a run, rendered offscreen to mp4 (imageio)."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import imageio.v2 as imageio

FPS = 30


class LastEpisodeRecorder(gym.Wrapper):
    """Keeps the rendered frames of episode number `record_episode` (0-based) of this env, and no others:
    only that episode pays for rendering."""

    def __init__(self, env: gym.Env, record_episode: int):
        super().__init__(env)
        self.record_episode = record_episode
        self.episode = -1
        self.frames: list = []

    def _recording(self) -> bool:
        return self.episode == self.record_episode

    def reset(self, **kwargs):
        result = super().reset(**kwargs)
        self.episode += 1
        if self._recording():
            self.frames = [self.env.render()]
        return result

    def step(self, action):
        result = super().step(action)
        if self._recording():
            self.frames.append(self.env.render())
        return result

    def write(self, path) -> Path:
        if not self.frames:
            raise RuntimeError(f"episode {self.record_episode} was never played; nothing to write")
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with imageio.get_writer(path, fps=FPS, macro_block_size=1) as writer:
            for frame in self.frames:
                writer.append_data(frame)
        return path
