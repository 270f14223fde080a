"""Videos of the final policy: the last online episode of a run, rendered offscreen to mp4 (imageio)."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import imageio.v2 as imageio

FPS = 30


class LastEpisodeRecorder(gym.Wrapper):
    """Keeps the rendered frames of episode number `record_episode` (0-based) of this env, and no others:
    only that episode pays for rendering. `record_episode=None` films every episode and keeps the latest
    (a run that a stopping rule may end early), each to at most `max_frames` frames (None: all), so that
    a long run pays for its first frames only. A frame that fails to render stops the recording, never
    the episode: the run goes on, and `write` raises with the cause (`error`)."""

    def __init__(self, env: gym.Env, record_episode: int | None, max_frames: int | None = None):
        super().__init__(env)
        if max_frames is not None and max_frames < 1:
            raise ValueError(f"max_frames must be a positive integer or None, got {max_frames!r}")
        self.record_episode, self.max_frames = record_episode, max_frames
        self.episode = -1
        self.frames: list = []
        self.error: BaseException | None = None

    def _recording(self) -> bool:
        return (self.record_episode in (None, self.episode) and self.error is None
                and (self.max_frames is None or len(self.frames) < self.max_frames))

    def _capture(self) -> None:
        try:
            self.frames.append(self.env.render())
        except Exception as error:  # a GL failure must not lose the run that is being filmed
            self.error, self.frames = error, []

    def reset(self, **kwargs):
        result = super().reset(**kwargs)
        self.episode += 1
        if self.record_episode in (None, self.episode):
            self.frames = []
        if self._recording():
            self._capture()
        return result

    def step(self, action):
        result = super().step(action)
        if self._recording():
            self._capture()
        return result

    def write(self, path) -> Path:
        if self.error is not None:
            raise RuntimeError(f"rendering episode {self.episode} failed: {type(self.error).__name__}: "
                               f"{self.error}") from self.error
        if not self.frames:
            raise RuntimeError(f"episode {self.record_episode} was never played; nothing to write")
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with imageio.get_writer(path, fps=FPS, macro_block_size=1) as writer:
            for frame in self.frames:
                writer.append_data(frame)
        return path
