"""The PD part: the operational space controller."""
