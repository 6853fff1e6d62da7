#!/usr/bin/env python3
"""Writes the small tight scenes of scenes/tight/: layouts where robots must take turns through a door,
a junction, a corridor or a field of posts (the kind of problem a new user writes first). Deterministic:
run it again and the files are the same bytes.

    python3 scenes/tight/make_tight_scenes.py   # from the repository root
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
R = 0.2  # every robot's radius


def rect(x0, y0, x1, y1):
    return {"outer": [[x0, y0], [x1, y0], [x1, y1], [x0, y1]], "holes": []}


def robot(start, goal, label):
    return {"radius_m": R, "start": [round(start[0], 6), round(start[1], 6)],
            "goal": [round(goal[0], 6), round(goal[1], 6)], "label": label}


def frame(workspace, thickness=0.2):
    # Walls along the workspace's edges, outside it: the rooms', bays' and arms' outer walls. The field
    # sees only obstacles, not the workspace box, and would otherwise let robots be pushed out of it.
    (x0, y0), (x1, y1) = workspace
    t = thickness
    outer = [[x0 - t, y0 - t], [x1 + t, y0 - t], [x1 + t, y1 + t], [x0 - t, y1 + t]]
    return {"outer": outer, "holes": [[[x0, y0], [x0, y1], [x1, y1], [x1, y0]]]}


def write(name, description, workspace, polygons, circles, robots):
    polygons = polygons + [frame(workspace)]
    scene = {
        "format": "certnav-scene/1",
        "name": name,
        "description": description,
        "workspace": {"min": workspace[0], "max": workspace[1]},
        "obstacles": {"polygons": polygons, "circles": circles},
        "robots": robots,
    }
    with open(os.path.join(HERE, name + ".json"), "w") as f:
        json.dump(scene, f, indent=2, sort_keys=True)
        f.write("\n")


def door_swap(n):
    # Two 3 m x 3 m rooms side by side, a 0.2 m wall between them with a 0.8 m door in its middle.
    # n robots start in a column in the left room and go to the mirrored places in the right one, and
    # the other way round (robots alternate sides).
    wall = [rect(-0.1, -1.5, 0.1, -0.4), rect(-0.1, 0.4, 0.1, 1.5)]
    ys = [-1.0 + 2.0 * k / max(1, (n + 1) // 2 - 1) for k in range((n + 1) // 2)] if n > 1 else [0.0]
    robots = []
    for k in range(n):
        side = -1 if k % 2 == 0 else 1
        y = ys[k // 2] if n > 2 else (0.8 if k == 0 else -0.8)
        x = 1.5 + (0.5 if (k // 2) % 2 else 0.0)
        robots.append(robot((side * x, y), (-side * x, y), f"{'left' if side < 0 else 'right'} room to the other"))
    write(f"door-swap-{n}",
          f"Two 3 m x 3 m rooms joined by a 0.8 m door in a 0.2 m wall; {n} robots of radius {R} m swap rooms "
          "(alternately from the left and the right). Written by scenes/tight/make_tight_scenes.py.",
          [[-3.0, -1.5], [3.0, 1.5]], wall, [], robots)


def junction(n):
    # A plus-shaped junction of 1 m wide corridors, 3 m arms; robot k starts near the end of arm k and
    # goes to the end of the opposite arm.
    L = 3.5
    blocks = [rect(-L, -L, -0.5, -0.5), rect(0.5, -L, L, -0.5), rect(-L, 0.5, -0.5, L), rect(0.5, 0.5, L, L)]
    arms = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    robots = []
    for k in range(n):
        ax, ay = arms[k % 4]
        d = 2.8 - 0.7 * (k // 4)
        robots.append(robot((ax * d, ay * d), (-ax * d, -ay * d), "arm to the opposite arm"))
    write(f"junction-{n}",
          f"A plus-shaped junction of 1 m corridors with 3 m arms; {n} robots of radius {R} m cross to the opposite "
          "arm. Written by scenes/tight/make_tight_scenes.py.",
          [[-L, -L], [L, L]], blocks, [], robots)


def corridor(n):
    # A 5 m x 0.9 m corridor between two 1.5 m x 2 m bays; robots start in one bay and the other,
    # alternately, and cross to the other bay: they must pass each other in the corridor or wait in a bay.
    blocks = [rect(-2.5, -1.0, 2.5, -0.45), rect(-2.5, 0.45, 2.5, 1.0)]
    robots = []
    for k in range(n):
        side = -1 if k % 2 == 0 else 1
        row = k // 2
        start = (side * (3.0 + 0.5 * (row // 3)), -0.6 + 0.6 * (row % 3))
        goal = (-start[0], start[1])
        robots.append(robot(start, goal, "bay to the other bay"))
    write(f"corridor-{n}",
          f"A 5 m long, 0.9 m wide corridor between two 1.5 m x 2 m bays; {n} robots of radius {R} m cross to the "
          "other bay in both directions. Written by scenes/tight/make_tight_scenes.py.",
          [[-4.0, -1.0], [4.0, 1.0]], blocks, [], robots)


def posts(n):
    # A 6 m x 6 m square with a 5 x 5 grid of posts (radius 0.15 m, 0.9 m apart); n robots on a circle
    # of radius 2.7 m go to the antipodal point.
    circles = [{"center": [0.9 * i, 0.9 * j], "radius_m": 0.15} for i in range(-2, 3) for j in range(-2, 3)]
    robots = []
    for k in range(n):
        a = 2 * math.pi * k / n + math.pi / n
        p = (2.7 * math.cos(a), 2.7 * math.sin(a))
        robots.append(robot(p, (-p[0], -p[1]), "to the antipodal point"))
    write(f"posts-{n}",
          f"A 6 m x 6 m square with a 5 x 5 grid of posts (radius 0.15 m, 0.9 m apart); {n} robots of radius {R} m "
          "go to the antipodal point of a 2.7 m circle. Written by scenes/tight/make_tight_scenes.py.",
          [[-3.0, -3.0], [3.0, 3.0]], [], circles, robots)


# The scenes below were written after the escape portfolio had been tuned on the five above, to measure
# it on layouts it had not seen (zigzag then led to the make-way's side-steps).

def t_junction(n):
    # T: a 1 m horizontal corridor (x in [-3.5,3.5], y in [-0.5,0.5]) and a 1 m stem going down to y=-3.5
    blocks = [rect(-3.5, -3.5, -0.5, -0.5), rect(0.5, -3.5, 3.5, -0.5)]
    ends = [(-3.0, 0.0), (3.0, 0.0), (0.0, -3.0)]
    robots = []
    for k in range(n):
        s = ends[k % 3]; g = ends[(k + 1) % 3]
        back = 0.6 * (k // 3)
        s = (s[0] - math.copysign(back, s[0]) if s[0] else s[0], s[1] + back if s[1] else s[1])
        if k >= 3:
            g = ends[(k + 1) % 3]
            g = (g[0] - math.copysign(back, g[0]) if g[0] else g[0], g[1] + back if g[1] else g[1])
        robots.append(robot(s, g, "end to the next end"))
    write(f"t-junction-{n}", f"A T junction of 1 m corridors (3 m arms); {n} robots of radius {R} m go from the end of one arm to the next one's, the later ones queued behind. Written by scenes/tight/make_tight_scenes.py.", [[-3.5, -3.5], [3.5, 0.5]], blocks, [], robots)

def three_rooms(n):
    # three 2.5 m x 3 m rooms in a row, 0.2 m walls with 0.8 m doors, door 1 high, door 2 low
    walls = [rect(-1.35, -1.5, -1.15, 0.3), rect(-1.35, 1.1, -1.15, 1.5),
             rect(1.15, -1.5, 1.35, -1.1), rect(1.15, -0.3, 1.35, 1.5)]
    robots = []
    for k in range(n):
        side = -1 if k % 2 == 0 else 1
        y = -1.05 + 0.7 * (k // 2)
        robots.append(robot((side * 3.0, y), (-side * 3.0, -y), "outer room to the other"))
    write(f"three-rooms-{n}", f"Three rooms in a row joined by 0.8 m doors, the first high in its wall and the second low; {n} robots of radius {R} m cross from an outer room to the other (mirrored). Written by scenes/tight/make_tight_scenes.py.", [[-4.0, -1.5], [4.0, 1.5]], walls, [], robots)

def pillar(n):
    # a 5 m x 5 m room with a 2 m x 2 m pillar in the middle; robots swap antipodally around it
    blocks = [rect(-1.0, -1.0, 1.0, 1.0)]
    robots = []
    for k in range(n):
        a = 2 * math.pi * k / n
        p = (2.0 * math.cos(a), 2.0 * math.sin(a))
        robots.append(robot(p, (-p[0], -p[1]), "antipodal around the pillar"))
    write(f"pillar-{n}", f"A 5 m x 5 m room with a 2 m x 2 m pillar in its middle; {n} robots of radius {R} m on a 2 m circle go to the antipodal point. Written by scenes/tight/make_tight_scenes.py.", [[-2.5, -2.5], [2.5, 2.5]], blocks, [], robots)

def zigzag(n):
    # S-shaped 1 m corridor: three horizontal lanes joined at alternate ends
    blocks = [rect(-3.0, -0.5, 2.0, -0.3), rect(-2.0, 0.7, 3.0, 0.9)]
    # lanes: y in [-1.5,-0.5], [-0.3,0.7], [0.9,1.9]; workspace x [-3,3], y [-1.5,1.9]
    robots = []
    for k in range(n):
        if k % 2 == 0: s, g = (-2.5 + 0.6 * (k // 2), -1.0), (2.5 - 0.6 * (k // 2), 1.4)
        else: s, g = (2.5 - 0.6 * (k // 2), 1.4), (-2.5 + 0.6 * (k // 2), -1.0)
        robots.append(robot(s, g, "lane end to the other lane end"))
    write(f"zigzag-{n}", f"An S-shaped corridor: three 1 m lanes joined at alternate ends, no place to step aside; {n} robots of radius {R} m go from one end lane to the other (both ways). Written by scenes/tight/make_tight_scenes.py.", [[-3.0, -1.5], [3.0, 1.9]], blocks, [], robots)

def aisles(n):
    # a 7 m x 5 m warehouse with three 4 m shelves (0.6 m deep), aisles 1.0 m wide; robots go from one aisle to another
    shelves = [rect(-2.0, -1.45, 2.0, -1.05), rect(-2.0, -0.2, 2.0, 0.2), rect(-2.0, 1.05, 2.0, 1.45)]
    # aisles centred at y = -2.2 (bottom), -0.5, 1.1, 2.6? keep inside [-2.5,2.5]
    lanes = [-1.975, -0.625, 0.625, 1.975]
    robots = []
    for k in range(n):
        s = (-1.5 + 1.0 * (k // 4), lanes[k % 4])
        g = (1.5 - 1.0 * (k // 4), lanes[(k + 2) % 4])
        robots.append(robot(s, g, "aisle to the next aisle"))
    write(f"aisles-{n}", f"A warehouse: three 4 m shelves, four aisles 0.85-1.05 m wide; {n} robots of radius {R} m go from one aisle to the one two over. Written by scenes/tight/make_tight_scenes.py.", [[-3.5, -2.5], [3.5, 2.5]], shelves, [], robots)


if __name__ == "__main__":
    door_swap(3)
    door_swap(6)
    junction(4)
    corridor(4)
    posts(8)
    t_junction(3)
    t_junction(6)
    three_rooms(4)
    three_rooms(8)
    pillar(6)
    pillar(10)
    zigzag(4)
    zigzag(6)
    aisles(6)
