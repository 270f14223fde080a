"""Videos of the final policy: the last online episode of a run, rendered offscreen to mp4 (imageio), with
an overlay naming the method, the episode, the step and the return."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import imageio.v2 as imageio
import numpy as np
from PIL import Image, ImageDraw

FPS = 30


def overlay(frame: np.ndarray, text: str) -> np.ndarray:
    """The frame with `text` in a dark band along its top (Pillow's default font), so that a video says
    what it shows: the method, the episode, the step and the return so far."""
    image = Image.fromarray(np.ascontiguousarray(frame))
    draw = ImageDraw.Draw(image)
    draw.rectangle((0, 0, image.width, 12), fill=(0, 0, 0))
    draw.text((2, 1), text, fill=(255, 255, 255))
    return np.asarray(image)


class LastEpisodeRecorder(gym.Wrapper):
    """Keeps the rendered frames of episode number `record_episode` (0-based) of this env, and no others:
    only that episode pays for rendering. `record_episode=None` films every episode and keeps the latest
    (a run that a stopping rule may end early), each to at most `max_frames` frames (None: all), so that
    a long run pays for its first frames only. A frame that fails to render stops the recording, never
    the episode: the run goes on, and `write` raises with the cause (`error`)."""

    def __init__(self, env: gym.Env, record_episode: int | None, max_frames: int | None = None, label: str = ""):
        super().__init__(env)
        if max_frames is not None and max_frames < 1:
            raise ValueError(f"max_frames must be a positive integer or None, got {max_frames!r}")
        self.record_episode, self.max_frames, self.label = record_episode, max_frames, label
        self.episode = -1
        self.step_in_episode, self.episode_return = 0, 0.0
        self.frames: list = []
        self.error: BaseException | None = None

    def _recording(self) -> bool:
        return (self.record_episode in (None, self.episode) and self.error is None
                and (self.max_frames is None or len(self.frames) < self.max_frames))

    def _capture(self) -> None:
        try:
            self.frames.append(overlay(self.env.render(), f"{self.label}  episode {self.episode + 1}  step "
                                       f"{self.step_in_episode}  return {self.episode_return:g}"))
        except Exception as error:  # a GL failure must not lose the run that is being filmed
            self.error, self.failed_episode, self.frames = error, self.episode, []

    def reset(self, **kwargs):
        result = super().reset(**kwargs)
        self.episode += 1
        self.step_in_episode, self.episode_return = 0, 0.0
        if self.record_episode in (None, self.episode):
            self.frames = []
        if self._recording():
            self._capture()
        return result

    def step(self, action):
        result = super().step(action)
        self.step_in_episode += 1
        self.episode_return += float(result[1])
        if self._recording():
            self._capture()
        return result

    def write(self, path) -> Path:
        if self.error is not None:
            raise RuntimeError(f"rendering episode {self.failed_episode} failed: {type(self.error).__name__}: "
                               f"{self.error}") from self.error
        if not self.frames:
            raise RuntimeError(f"episode {self.record_episode} was never played; nothing to write")
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with imageio.get_writer(path, fps=FPS, macro_block_size=1) as writer:
            for frame in self.frames:
                writer.append_data(frame)
        return path
