"""The APEX study on the Unitree Go2: grids and schedules for experiment_launcher."""
