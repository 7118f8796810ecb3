"""Small dataset specs for the dataset tests: a few trajectories of a few
hundred particles, so a whole dataset takes seconds."""

import json


def small_spec(**changes):
    spec = {
        "name": "small",
        "scene": {"domain": {"width": 1, "height": 0.8}, "spacing": 0.025},
        "blocks": {
            "count": [1, 2],
            "shapes": ["rectangle", "circle"],
            "size": [0.15, 0.3],
            "region": {"min": [0.05, 0.05], "max": [0.95, 0.75]},
            "velocity": {"min": [-1, -1], "max": [1, 0.5]},
            "materials": ["water", "slime"],
        },
        "trajectory": {"frames": 12, "dt": 0.05},
        "splits": {"train": 3, "valid": 1, "test": 1},
        "seed": 11,
    }
    for key, value in changes.items():
        spec[key] = value
    return spec


def write_spec(path, spec):
    path.write_text(json.dumps(spec, indent=2) + "\n")
    return path
