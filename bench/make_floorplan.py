#!/usr/bin/env python3
"""Procedural floor plans as ROS maps (PGM + YAML) and their robot-less scenes, for measuring certnav on
maps it was never tuned on.

Two layouts, each drawn from its seed alone (random.Random(seed), so the same seed gives the same bytes):
- office: a corridor (1.4-2.4 m wide) across the floor with rooms 3-6 m wide on both sides, each with one
  door (0.8-1.2 m) at a random place in its corridor wall, and up to two desks;
- warehouse: a hall with rows of shelves (0.6-1 m deep, aisles 1.2-2 m), a cross aisle through every row
  and a few pillars.
Both get what real scans have: walls 0.15-0.2 m thick, isolated occupied pixels near the walls, a band of
unknown (205) round the building, and every third seed the image stored negated (negate: 1). 0.05 m per
pixel, 36 m x 22 m inside the unknown band.

Usage: python3 bench/make_floorplan.py office|warehouse SEED OUT_DIR [SWAP]
writes OUT_DIR/NAME.pgm, NAME.yaml and NAME.json (the scene, no robots: add them with
`certnav scene sample NAME.json --robots N --seed S`), NAME = KIND-SEED; with SWAP > 0 (offices) also
NAME-swap-SWAP.json: SWAP robots in each of two rooms (picked by the seed) going to places in the other,
so that they cross in the corridor and meet in each other's doors.
"""
import json
import os
import random
import sys

RESOLUTION_M = 0.05
WIDTH_M, HEIGHT_M = 36.0, 22.0
FREE, OCCUPIED, UNKNOWN = 254, 0, 205


class Grid:
    """The image, row 0 at the top (PGM order), drawn in metres from the bottom-left corner."""

    def __init__(self):
        self.nx, self.ny = int(WIDTH_M / RESOLUTION_M), int(HEIGHT_M / RESOLUTION_M)
        self.rows = [[FREE] * self.nx for _ in range(self.ny)]

    def fill(self, x0, y0, x1, y1, value=OCCUPIED):
        for j in range(max(0, int(y0 / RESOLUTION_M)), min(self.ny, int(y1 / RESOLUTION_M))):
            row = self.rows[self.ny - 1 - j]
            for i in range(max(0, int(x0 / RESOLUTION_M)), min(self.nx, int(x1 / RESOLUTION_M))):
                row[i] = value

    def outer_walls(self, t):
        self.fill(0, 0, WIDTH_M, t)
        self.fill(0, HEIGHT_M - t, WIDTH_M, HEIGHT_M)
        self.fill(0, 0, t, HEIGHT_M)
        self.fill(WIDTH_M - t, 0, WIDTH_M, HEIGHT_M)


def office(rng, grid, t):
    """Draws the office; returns its rooms as (x0, y0, x1, y1, desks), desks as (x0, y0, x1, y1)."""
    rooms = []
    grid.outer_walls(t)
    y0 = 9.0 + rng.uniform(-1.5, 1.5)
    y1 = y0 + rng.uniform(1.4, 2.4)  # the corridor between y0 and y1
    grid.fill(0, y0 - t, WIDTH_M, y0)
    grid.fill(0, y1, WIDTH_M, y1 + t)
    for below in (True, False):
        x = t
        while x < WIDTH_M - 3.0:
            w = rng.uniform(3.0, 6.0)
            if x + w > WIDTH_M - t - 2.0:
                w = WIDTH_M - t - x
            if below:
                grid.fill(x + w, t, x + w + t, y0 - t)
            else:
                grid.fill(x + w, y1 + t, x + w + t, HEIGHT_M - t)
            door = rng.uniform(0.8, 1.2)
            door_x = rng.uniform(x + 0.4, x + w - door - 0.4)
            if below:
                grid.fill(door_x, y0 - t, door_x + door, y0, FREE)
            else:
                grid.fill(door_x, y1, door_x + door, y1 + t, FREE)
            desks = []
            for _ in range(rng.randint(0, 2)):  # desks, not in front of the door
                dw, dh = rng.uniform(0.6, 1.6), rng.uniform(0.5, 1.0)
                dx = rng.uniform(x + 0.5, x + w - dw - 0.3)
                dy = rng.uniform(t + 0.5, y0 - t - dh - 1.4) if below else rng.uniform(y1 + t + 1.4, HEIGHT_M - t - dh - 0.5)
                if abs(dx - door_x) >= 1.5:
                    grid.fill(dx, dy, dx + dw, dy + dh)
                    desks.append((dx, dy, dx + dw, dy + dh))
            rooms.append((x, t, x + w, y0 - t, desks) if below else (x, y1 + t, x + w, HEIGHT_M - t, desks))
            x += w + t
    return rooms


def warehouse(rng, grid, t):
    grid.outer_walls(t)
    cross = rng.uniform(0.35, 0.65) * WIDTH_M
    y = 2.0
    while y < HEIGHT_M - 2.5:
        depth, aisle = rng.uniform(0.6, 1.0), rng.uniform(1.2, 2.0)
        x0, x1 = 2.0 + rng.uniform(0, 1.0), WIDTH_M - 2.0 - rng.uniform(0, 1.0)
        half = rng.uniform(0.6, 0.9)  # half the cross aisle's width
        grid.fill(x0, y, cross - half, y + depth)
        grid.fill(cross + half, y, x1, y + depth)
        y += depth + aisle
    for _ in range(6):
        px, py = rng.uniform(1.0, WIDTH_M - 1.5), rng.uniform(1.0, HEIGHT_M - 1.5)
        grid.fill(px, py, px + 0.4, py + 0.4)
    return []


def speckle(rng, grid):
    """Isolated occupied pixels within two pixels of a wall, as a scan leaves them."""
    for _ in range(400):
        i, j = rng.randrange(grid.nx), rng.randrange(grid.ny)
        near = any(grid.rows[jj][ii] == OCCUPIED for jj in range(max(0, j - 2), min(grid.ny, j + 3))
                   for ii in range(max(0, i - 2), min(grid.nx, i + 3)))
        if grid.rows[j][i] == FREE and near:
            grid.rows[j][i] = OCCUPIED


BAND_M = 1.0
ORIGIN = (-3.0, 2.0)  # the image's bottom-left corner in the map frame


def to_map(p):
    return [round(p[0] + BAND_M + ORIGIN[0], 3), round(p[1] + BAND_M + ORIGIN[1], 3)]


def places(room, spacing=0.7, margin=0.55):
    """Lattice points of a room clear of its walls and desks by `margin` (robots of radius 0.2)."""
    x0, y0, x1, y1, desks = room
    out = []
    y = y0 + margin
    while y <= y1 - margin:
        x = x0 + margin
        while x <= x1 - margin:
            if all(not (d[0] - margin < x < d[2] + margin and d[1] - margin < y < d[3] + margin) for d in desks):
                out.append((x, y))
            x += spacing
        y += spacing
    return out


def swap_robots(rng, rooms, per_room):
    """per_room robots in each of two rooms, each going to a place in the other (they cross in the corridor and
    pass each other's doors), or [] when no two rooms have the places."""
    if len(rooms) < 2:
        return []
    for _ in range(50):
        a, b = rng.sample(range(len(rooms)), 2)
        pa, pb = places(rooms[a]), places(rooms[b])
        if len(pa) >= per_room and len(pb) >= per_room:
            sa, sb = rng.sample(pa, per_room), rng.sample(pb, per_room)
            return [{"start": to_map(s), "goal": to_map(g), "radius_m": 0.2, "label": f"room {a} to room {b}" if k < per_room else f"room {b} to room {a}"}
                    for k, (s, g) in enumerate(list(zip(sa, sb)) + list(zip(sb, sa)))]
    return []


def write_scene(out_dir, scene):
    with open(os.path.join(out_dir, scene["name"] + ".json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


def write(kind, seed, out_dir, swap=0):
    rng = random.Random(seed)
    grid = Grid()
    thickness = 0.15 + 0.05 * rng.random()
    rooms = (office if kind == "office" else warehouse)(rng, grid, thickness)
    speckle(rng, grid)
    band = int(BAND_M / RESOLUTION_M)
    nx = grid.nx + 2 * band
    rows = [[UNKNOWN] * nx for _ in range(band)] + [[UNKNOWN] * band + r + [UNKNOWN] * band for r in grid.rows] + \
        [[UNKNOWN] * nx for _ in range(band)]
    negate = seed % 3 == 0
    if negate:
        rows = [[255 - v for v in r] for r in rows]
    name = f"{kind}-{seed}"
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name + ".pgm"), "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (nx, len(rows)))
        for r in rows:
            f.write(bytes(r))
    with open(os.path.join(out_dir, name + ".yaml"), "w") as f:
        f.write(f"image: {name}.pgm\nresolution: {RESOLUTION_M}\norigin: [{ORIGIN[0]}, {ORIGIN[1]}, 0.0]\n"
                f"negate: {1 if negate else 0}\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")
    scene = {"format": "certnav-scene/1", "name": name,
             "description": f"procedural {kind} floor plan, seed {seed} (bench/make_floorplan.py)",
             "map": {"yaml": name + ".yaml"}, "robots": []}
    write_scene(out_dir, scene)
    if swap > 0:  # a second scene: robots swapping two rooms (random.Random(seed + 1000) picks them)
        scene["robots"] = swap_robots(random.Random(seed + 1000), rooms, swap)
        if not scene["robots"]:
            sys.exit(f"make_floorplan.py: {name} has no two rooms with {swap} places each for a swap")
        scene["name"] = f"{name}-swap-{swap}"
        scene["description"] += f"; {swap} robots in each of two rooms swap them"
        write_scene(out_dir, scene)
    return name


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5) or sys.argv[1] not in ("office", "warehouse"):
        sys.exit("usage: make_floorplan.py office|warehouse SEED OUT_DIR [SWAP]")
    print(write(sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4]) if len(sys.argv) == 5 else 0))
