"""The project's shared vocabulary, defined once.

Every layer (bridge, models, datasets, benchmark, reports) takes these names from here.
The orders are part of the results: the index of a command is its model branch, its
dataset code and, with the index of a density, part of every benchmark trial's seed
(``evaluation.runner.trial_seed``). Both tuples are append-only; a test pins them.
"""

COMMANDS = ("forward", "left", "right")
"""The high-level commands (Forward / Left / Right). Index = model branch = dataset code."""

TEST_DENSITIES = ("easy", "middle", "hard")
"""The traffic densities of the test scenes, lightest first."""

DENSITIES = TEST_DENSITIES + ("train",)
"""Every density: the test densities, then the training scenes. This one order is used
for tables and feeds trial seeds (its index): append only."""

OUTCOMES = ("success", "collision", "timeout", "off_route", "error")
"""How a trial ends; ``error`` is a trial that could not be played (SUMO or scene failure)."""

COLLISION_KINDS = ("rear_end_by_agent", "rear_end_by_ego", "side", "head_on", "pedestrian")
"""How a collision is classified from the relative heading and position."""
