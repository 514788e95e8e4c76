"""The SPL own-team frame shared by the pitch and recognition: what a robot reports relative to itself, on the field."""

from __future__ import annotations

import numpy as np


def ball_on_field(x, y, theta, ball_x, ball_y):
    """The ball's field position from the robot's pose and the ball in the robot's frame (+x forward):
    p + R(theta) b. Works on numbers and on arrays alike."""
    c, s = np.cos(theta), np.sin(theta)
    return x + c * ball_x - s * ball_y, y + s * ball_x + c * ball_y
