"""The top view of a world state as an RGB array (numpy only): the field in
green, the goal mouth in yellow on the wall x = +length/2, the robots as
oriented boxes (robot colours of the report), the ball in orange."""
import numpy as np

_ROBOT_COLOURS = ((40, 90, 220), (220, 60, 60), (150, 60, 200), (30, 160, 160))


def top_view(field, state, scale=80):
    """field: Env.field (length, width, goal_width, ball_radius, robots);
    state: Env.state(). Returns an H x W x 3 uint8 array, `scale` px per metre."""
    length, width = field["length"], field["width"]
    margin = 0.2
    w = int(round((length + 2 * margin) * scale))
    h = int(round((width + 2 * margin) * scale))
    img = np.empty((h, w, 3), dtype=np.uint8)
    img[:] = (90, 90, 90)
    xs = (np.arange(w) + 0.5) / scale - (length / 2 + margin)
    ys = (width / 2 + margin) - (np.arange(h) + 0.5) / scale
    X, Y = np.meshgrid(xs, ys)
    img[(np.abs(X) <= length / 2) & (np.abs(Y) <= width / 2)] = (40, 140, 60)
    goal = (X > length / 2) & (X < length / 2 + margin * 0.8) & (np.abs(Y) < field["goal_width"] / 2)
    img[goal] = (230, 210, 40)
    for i, (pose, body) in enumerate(zip(state["robots"], field["robots"])):
        x, y, theta = pose[0], pose[1], pose[2]
        c, s = np.cos(theta), np.sin(theta)
        dx, dy = X - x, Y - y
        along, across = dx * c + dy * s, -dx * s + dy * c
        inside = (np.abs(along) <= body[0] / 2) & (np.abs(across) <= body[1] / 2)
        img[inside] = _ROBOT_COLOURS[i % len(_ROBOT_COLOURS)]
        front = inside & (along > body[0] / 4)
        img[front] = (250, 250, 250)
    bx, by = state["ball"][0], state["ball"][1]
    img[(X - bx) ** 2 + (Y - by) ** 2 <= field["ball_radius"] ** 2] = (255, 140, 0)
    return img
