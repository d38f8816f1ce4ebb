#!/usr/bin/env python3
"""Writes small-town.json: the thesis's Small Town (sec. 4.6) as an edit script.

The town is a 4 x 4 grid of 36 m blocks with 14 m streets; the middle four
blocks are a plaza. Group motion clips from `crowd generate` (walk-straight,
walk-turn, chatting, loiterers) are generated once each, copied, and pasted
(with per-character variation) into the streets in both directions and into
the plaza, at time offsets that keep the streets busy for a minute. In the
plaza's north-west quarter a walk is stitched to a turn, a group is deformed
by a drag, another cut in two with one half moved, one cropped, one rotated
and one shifted in time.

The script starts from an empty scene:
    troupe crowd edit --ops examples/crowd/small-town.json --out small-town.json
    troupe crowd bench --scene examples/crowd/small-town.json

Deterministic: the layout comes from a fixed seed; run it again to rewrite
the same file.
"""
import math
import random

from ops_file import write_ops

BLOCK, STREET = 36.0, 14.0
PERIOD = BLOCK + STREET  # 50 m from one street's centre to the next
LANE = 3.0  # metres from a street's centre line: +direction on the right
PLAZA = (STREET + PERIOD, STREET + PERIOD + 2 * BLOCK + STREET)  # x and y range of the plaza: 64 .. 150

ops = []
cages = 0  # cages in the scene so far (paste, duplicate and generate each add one)


def op(o):
    global cages
    ops.append(o)
    if o["op"] in ("generate", "paste", "duplicate_with_variation") and o.get("make_cage", True):
        cages += 1
    if o["op"] == "cut":
        cages += 1
    if o["op"] == "make_cage":
        cages += 1
    return cages - 1


def r(v):
    return round(v, 3)


# ---- the town: twelve blocks around a plaza
for i in range(4):
    for j in range(4):
        if i in (1, 2) and j in (1, 2):
            continue
        x0, y0 = STREET + i * PERIOD, STREET + j * PERIOD
        op({"op": "add_obstacle", "polygon": [[x0, y0], [x0 + BLOCK, y0], [x0 + BLOCK, y0 + BLOCK], [x0, y0 + BLOCK]]})

rng = random.Random(4)

# ---- the plaza: 64 .. 150 m both ways. Its north-west quarter is kept for
# the edits below; the other three quarters get turning groups, chatting
# strollers and loiterers at time offsets.
lo, hi = PLAZA
pmid = (lo + hi) / 2


def plaza_spot(quarter_ok):
    while True:
        x, y = rng.uniform(lo + 8, hi - 8), rng.uniform(lo + 8, hi - 8)
        if quarter_ok(x, y):
            return x, y


def not_nw(x, y):
    return not (x < pmid and y > pmid)



# ---- street traffic: one walk-straight clip, pasted along every street
# segment between two blocks, both directions, at time offsets 0 .. 40 s.
# A clip is centred on the origin heading +x and walks 26 m in 20 s.
street_slots = []
for k in range(5):  # street centre lines at 7, 57, 107, 157, 207
    centre = STREET / 2 + k * PERIOD
    for seg in range(4):
        mid = STREET + seg * PERIOD + BLOCK / 2  # the middle of the segment between two blocks
        if k in (2,) and seg in (1, 2):
            continue  # the plaza's middle street: left to the plaza's own groups
        street_slots.append(((mid, centre - LANE), 0.0))  # horizontal, heading +x
        street_slots.append(((mid, centre + LANE), 180.0))  # heading −x
        street_slots.append(((centre + LANE, mid), 90.0))  # vertical, heading +y
        street_slots.append(((centre - LANE, mid), 270.0))  # heading −y

first_slot, first_heading = street_slots[0]
# Each source clip gets ids of its own (first_id), so "copy" can name its
# characters: a space cage would also take whoever else walks there.
SOURCE_IDS = {"walk-straight": 1, "walk-turn": 13, "chatting": 25, "loiterers": 28}
SOURCE_SIZE = {"walk-straight": 12, "walk-turn": 12, "chatting": 3, "loiterers": 2}


def copy_source(kind):
    op({"op": "copy", "characters": list(range(SOURCE_IDS[kind], SOURCE_IDS[kind] + SOURCE_SIZE[kind]))})


# The four source clips first (ids 1 .. 29; every paste takes ids above them).
op({"op": "generate", "kind": "walk-straight", "seed": 1, "offset": [r(first_slot[0]), r(first_slot[1])],
    "make_cage": False, "first_id": SOURCE_IDS["walk-straight"]})
PLAZA_CLIPS = (("walk-turn", 2, 6), ("chatting", 3, 34), ("loiterers", 4, 24))
source_at = {}
for kind, seed, copies in PLAZA_CLIPS:
    source_at[kind] = plaza_spot(not_nw)
    op({"op": "generate", "kind": kind, "seed": seed, "offset": [r(source_at[kind][0]), r(source_at[kind][1])],
        "make_cage": False, "first_id": SOURCE_IDS[kind]})
copy_source("walk-straight")
pastes = 0
for n, ((x, y), heading) in enumerate(street_slots):
    for t0 in (0.0, 20.0, 40.0):
        if n == 0 and t0 == 0.0:
            continue  # the generated clip itself
        if rng.random() < 0.75:
            continue  # about a quarter of the slots and times
        op({"op": "duplicate_with_variation", "pivot": [r(first_slot[0]), r(first_slot[1])],
            "offset": [r(x - first_slot[0]), r(y - first_slot[1])], "rotation_deg": heading,
            "time_offset": r(t0 + rng.uniform(0, 6)), "jitter": 0.3, "time_jitter": 1.0, "vary_clip": True,
            "seed": n * 3 + int(t0 / 20) + 1, "make_cage": False})
        pastes += 1

for kind, seed, copies in PLAZA_CLIPS:
    x, y = source_at[kind]
    copy_source(kind)
    for n in range(copies):
        px, py = plaza_spot(not_nw)
        op({"op": "duplicate_with_variation", "pivot": [r(x), r(y)], "offset": [r(px - x), r(py - y)],
            "rotation_deg": r(rng.uniform(0, 360)), "time_offset": r(rng.uniform(0, 40)), "jitter": 0.2,
            "time_jitter": 2.0, "vary_clip": True, "seed": 100 * seed + n, "make_cage": False})

# ---- the north-west quarter: stitch, deform, divide, crop, rotate, shift.
nw_x, nw_y = lo + 6, pmid + 6  # its south-west corner, inside the plaza
# A walk east along the quarter's south edge, stitched to a turn placed
# elsewhere: the turn is moved to where the walk ends and joined to it.
a = op({"op": "generate", "kind": "walk-straight", "seed": 5, "offset": [r(nw_x + 14), r(nw_y + 2)],
        "make_cage": True})
b = op({"op": "generate", "kind": "walk-turn", "seed": 6, "offset": [r(nw_x + 4), r(nw_y + 26)],
        "time_offset": 30.0, "make_cage": True})
op({"op": "stitch", "cages": [a, b], "gap": 1.5})
# Chatting strollers across the quarter's north: a drag bends their path.
c = op({"op": "generate", "kind": "chatting", "seed": 7, "offset": [r(nw_x + 12), r(hi - 10)],
        "time_offset": 5.0, "make_cage": True})
op({"op": "drag", "cage": c, "handles": [{"vertex": 0, "by": [0.0, -3.0]}], "steps": 10})
# A second straight walk, divided by a cut across its middle; the front
# half walks on 20 s later.
d = op({"op": "generate", "kind": "walk-straight", "seed": 8, "offset": [r(nw_x + 14), r(nw_y + 14)],
        "time_offset": 10.0, "make_cage": True})
op({"op": "cut", "cage": d, "polyline": [[r(nw_x + 14), r(nw_y + 6)], [r(nw_x + 14.01), r(nw_y + 22)]]})
op({"op": "transform", "cage": d + 1, "time_offset": 20.0})
# Loiterers rotated by 30 degrees about their centre, then their cage
# cropped to the first half of their wander.
ex, ey = nw_x + 28, nw_y + 26
e = op({"op": "generate", "kind": "loiterers", "seed": 9, "offset": [r(ex), r(ey)], "make_cage": True})
op({"op": "transform", "cage": e, "rotation_deg": 30.0})
op({"op": "crop", "cage": e, "lasso": [[r(ex + 4), r(ey - 12)], [r(ex + 16), r(ey - 12)], [r(ex + 16), r(ey + 12)],
                                        [r(ex + 4), r(ey + 12)]]})

out = write_ops("small-town.json", ops)
print(f"wrote {out}: {len(ops)} ops, {pastes} street pastes")
