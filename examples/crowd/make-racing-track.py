#!/usr/bin/env python3
"""Writes racing-track.json: the thesis's Racing Track (sec. 4.6) as an edit script.

A 60-runner straight run (`crowd generate straight-run`, 12 rows of 5,
3.3 m/s) has one cage fitted onto a curved track: a semicircle of radius
26 m between an infield and an outer wall (obstacles). Halfway round, a low
ceiling (a region) slows whoever runs under it to 30 % of their speed; the
rows behind would run into the ones slowed ahead, so a time cage over the
runners' tracks is dragged to delay each row a little more than the one in
front (coordinated time warping), and nobody collides.

    troupe crowd edit --ops examples/crowd/racing-track.json --out racing-track.json
"""
import math

from ops_file import write_ops

R = 26.0                 # the track's centre line, metres from the centre
CENTRE = (-40.0, R)      # the run starts at (-40, 0) heading +x and turns left
LENGTH = math.pi * R     # half a lap
ROWS, COLS = 12, 5
ROW_DELAY = 0.35         # seconds each row waits more than the one in front


def on_arc(s, d=0.0):
    """The point s metres along the centre line and d metres to its left."""
    a = s / R
    return [round(CENTRE[0] + (R - d) * math.sin(a), 3), round(CENTRE[1] - (R - d) * math.cos(a), 3)]


def annulus(s0, s1, r_in, r_out, n=12):
    """A ring sector between arc lengths s0 and s1, radii r_in .. r_out."""
    outer = [on_arc(s0 + (s1 - s0) * k / n, R - r_out) for k in range(n + 1)]
    inner = [on_arc(s1 - (s1 - s0) * k / n, R - r_in) for k in range(n + 1)]
    return outer + inner


ops = [
    {"op": "generate", "kind": "straight-run", "seed": 1, "make_cage": True},
    # The infield and the outer wall, as ring sectors around the half lap.
    {"op": "add_obstacle", "polygon": annulus(-4, LENGTH + 4, 12.0, 21.0, 24)},
    {"op": "add_obstacle", "polygon": annulus(-4, LENGTH / 2, 31.0, 33.0, 12)},
    {"op": "add_obstacle", "polygon": annulus(LENGTH / 2, LENGTH + 4, 31.0, 33.0, 12)},
    # The straight run's cage carried along the track's centre line.
    {"op": "fit", "cage": 0, "axis": [[-40, 0], [40, 0]],
     "curve": [on_arc(LENGTH * k / 60) for k in range(61)], "steps": 10},
    # The low ceiling, a quarter of the way round to halfway: 30 % speed.
    {"op": "slow_region", "polygon": annulus(0.3 * LENGTH, 0.45 * LENGTH, 20.0, 32.0), "speed_factor": 0.3,
     "ramp": 2.0, "gait": "walk"},
]

# Coordinated time warping: each row's time tracks in a time cage of their
# own (the time-track plane lists the runners row by row), shifted a
# little later than the row in front, so that under the ceiling, where
# everyone runs at 30 %, the rows keep their distance.
for row in range(1, ROWS):
    lo_row, hi_row = row * COLS - 0.5, row * COLS + COLS - 0.5
    ops.append({"op": "make_cage", "domain": "time", "lasso": [[-5.0, lo_row], [90.0, lo_row], [90.0, hi_row],
                                                               [-5.0, hi_row]], "margin": 0.3})
    ops.append({"op": "transform", "cage": row, "time_offset": round(row * ROW_DELAY, 3)})

out = write_ops("racing-track.json", ops)
print(f"wrote {out}: {len(ops)} ops")
