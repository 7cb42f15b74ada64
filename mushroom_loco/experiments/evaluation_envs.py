"""Which study a run folder belongs to, and the options of its evaluation env: what ``play``, the
model zoo and ``zoo.export`` rebuild from a run's config.json (each study declares its own)."""

from __future__ import annotations


def evaluation_env_options(config: dict) -> dict:
    """The env options of the run whose config.json is ``config``: a MAP run's (``map_g1``), an
    APEX run's (``apex``: it records a method), none for the thesis studies (their env name and
    dataset are the whole env, unless a run observed in the A1's heading frame)."""
    if str(config.get("env_name", "")).startswith("UnitreeG1"):
        from mushroom_loco.experiments import map_g1

        return map_g1.evaluation_env_options(config)
    if "method" in config:
        from mushroom_loco.experiments import apex

        return apex.evaluation_env_options(config)
    return {"heading_frame": True} if config.get("heading_frame") else {}
