"""Collision categories: solid shapes block rays; sensor shapes only when their tag is asked for."""

AGENT = 1 << 0
BOX = 1 << 1
OBSTACLE = 1 << 2
WALL = 1 << 3
TARGET = 1 << 4
GOAL = 1 << 5

SOLID = AGENT | BOX | OBSTACLE | WALL
SENSOR_CATEGORIES = {"target": TARGET, "goal": GOAL}
KIND_CATEGORY = {
    "agent": AGENT,
    "box": BOX,
    "obstacle": OBSTACLE,
    "wall": WALL,
    "target": TARGET,
    "goal": GOAL,
}
