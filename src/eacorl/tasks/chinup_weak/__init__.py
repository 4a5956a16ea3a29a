"""The chin-up on a weaker RH5: eacorl's variant, not the original study's; registered as task 'chinup-weak'
(entry point group eacorl.tasks).

Its one change from 'chinup' is design.torque_limit_scale = 0.5: every torque limit of RH5's design map
times 0.5, so tau_max(d) = 0.5 tau_default d. The original study states that RH5 as built cannot do the
chin-up within its joint limits (SPEC.md section 3); in our model it does (the `fixed` method succeeds in 5
of 6 seeds on 'chinup'). With every torque limit scaled, the robot as built (`fixed`, `quick` preset)
succeeded at 0.7 in two of three seeds, at 0.6 in one of three (seed 2), and at 0.5 in none (seeds 0-2, no
evaluation above 0 % in 10 generations): 0.5 is the mildest scale tried at which it fails in every seed
(docs/results/chinup_premise; in eacorl 0.2.0 this task was RH5 at 0.6). Task, config, environment,
presets and robot are the chin-up's.
"""

import dataclasses

from eacorl.tasks.chinup import TASK as CHINUP

TORQUE_LIMIT_SCALE = 0.5

# The chin-up's definition (task, config, env, robot, presets) with the one default changed.
TASK = dataclasses.replace(
    CHINUP,
    name="chinup-weak",
    defaults={"design": {"torque_limit_scale": TORQUE_LIMIT_SCALE}},
    note=(
        f"chinup-weak is eacorl's variant of the chin-up, not the original study's: RH5's torque limits x "
        f"{TORQUE_LIMIT_SCALE} (design.torque_limit_scale), the mildest scale tried at which the robot as "
        "built (method fixed, quick preset) failed the chin-up in every seed (3 of 3: "
        "docs/results/chinup_premise)."
    ),
)
