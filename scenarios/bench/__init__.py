"""``robotarena bench``: the arena's speed beside the engine alone and the slides' plain
Python loop; the step's stages timed one by one."""
