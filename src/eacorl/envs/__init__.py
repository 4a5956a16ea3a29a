"""Batched MuJoCo environments for co-design: any robot (model file + design map), any task
(eacorl.envs.task)."""
