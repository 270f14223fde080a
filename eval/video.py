"""Videos of the final policy: the last online episode of a run, rendered offscreen to mp4 (imageio)."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import imageio.v2 as imageio

FPS = 30


class LastEpisodeRecorder(gym.Wrapper):
    """Keeps the rendered frames of episode number `record_episode` (0-based) of this env, and no others:
    only that episode pays for rendering. A frame that fails to render stops the recording, never the
    episode: the run goes on, and `write` raises with the cause (`error`)."""

    def __init__(self, env: gym.Env, record_episode: int):
        super().__init__(env)
        self.record_episode = record_episode
        self.episode = -1
        self.frames: list = []
        self.error: BaseException | None = None

    def _recording(self) -> bool:
        return self.episode == self.record_episode and self.error is None

    def _capture(self) -> None:
        try:
            self.frames.append(self.env.render())
        except Exception as error:  # a GL failure must not lose the run that is being filmed
            self.error, self.frames = error, []

    def reset(self, **kwargs):
        result = super().reset(**kwargs)
        self.episode += 1
        if self._recording():
            self.frames = []
            self._capture()
        return result

    def step(self, action):
        result = super().step(action)
        if self._recording():
            self._capture()
        return result

    def write(self, path) -> Path:
        if self.error is not None:
            raise RuntimeError(f"rendering episode {self.record_episode} failed: {type(self.error).__name__}: "
                               f"{self.error}") from self.error
        if not self.frames:
            raise RuntimeError(f"episode {self.record_episode} was never played; nothing to write")
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with imageio.get_writer(path, fps=FPS, macro_block_size=1) as writer:
            for frame in self.frames:
                writer.append_data(frame)
        return path
