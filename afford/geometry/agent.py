"""The agent's public kinematics: where its hand is, and where a held object sits."""

from __future__ import annotations

import numpy as np

from afford.geometry.poses import AgentPose, Pose, quaternion_from_yaw


def hand_point(agent: AgentPose, reach: float, height: float) -> np.ndarray:
    """World position of the hand: `reach` in front of the agent's axis, at `height`."""
    return np.array((agent.x + reach * np.cos(agent.yaw), agent.y + reach * np.sin(agent.yaw), height))


def held_object_pose(agent: AgentPose, grip: tuple[float, float, float], reach: float, height: float) -> Pose:
    """Pose of an object held at its grip point in the canonical orientation (x along the heading,
    z up): its centre is at hand - R(yaw) @ grip."""
    c, s = np.cos(agent.yaw), np.sin(agent.yaw)
    gx, gy, gz = grip
    hand = hand_point(agent, reach, height)
    centre = hand - np.array((c * gx - s * gy, s * gx + c * gy, gz))
    return Pose(tuple(float(v) for v in centre), quaternion_from_yaw(agent.yaw))


def agent_for_hand(hand_xy: np.ndarray, yaw: float, reach: float) -> AgentPose:
    """The agent pose with heading `yaw` whose hand is over `hand_xy`."""
    return AgentPose(
        float(hand_xy[0] - reach * np.cos(yaw)), float(hand_xy[1] - reach * np.sin(yaw)), float(yaw)
    )
