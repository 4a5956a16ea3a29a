"""eacorl: evolutionary continuous adaptive RL-based robot co-design (EA-CoRL) on MuJoCo."""

__version__ = "0.1.0"
