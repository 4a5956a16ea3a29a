"""Watch a run's best policy: offscreen video and filmstrip, or MuJoCo's interactive viewer."""
