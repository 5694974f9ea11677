"""anv1's gymnasium environments, registered by string entry point so that registering them imports
neither the Flappy engine nor MuJoCo: ``gymnasium.make("anv1/FlappyBird-v0")``,
``gymnasium.make("anv1/HeadCentering-v0")``.
"""
from gymnasium.envs.registration import register, registry

_ENVS = {
    # The game's own frame cap truncates a Flappy episode (max_frames, the CLI's 10000).
    "anv1/FlappyBird-v0": dict(entry_point="anv1.envs.flappy_bird:FlappyBirdEnv"),
    # The paper's episode: 5 perceive-act steps, truncated by gymnasium's TimeLimit.
    "anv1/HeadCentering-v0": dict(entry_point="anv1.envs.head_centering:HeadCenteringEnv", max_episode_steps=5),
}

for _id, _kwargs in _ENVS.items():
    if _id not in registry:  # a reload must not warn about re-registration
        register(id=_id, **_kwargs)
