ground_force_vx 1 2 3
