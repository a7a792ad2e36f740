"""The physics: the arm in MuJoCo and the loads it carries."""
