"""cvarl from Python: CVA identification on numpy arrays, the soccer worlds as
PettingZoo-style multi-agent environments, and the runs of ``cvarl run``.

    import cvarl
    model = cvarl.identify(u, y, max_lag=10)      # cvarl.sysid.Model
    env = cvarl.env.SoccerEnv(world="sim")        # PettingZoo parallel API
    vec = cvarl.env.VectorSoccerEnv(64)           # N worlds stepped in C++
    run = cvarl.load_run("runs/paper")            # results, models, learned agents

docs/python.md in the source tree is the reference.
"""
from . import _cvarl
from .sysid import Model, Estimator, identify, load_model
from . import spaces
from . import env
from .run import Run, load_run
from . import image

__version__ = _cvarl.version
SOURCE_DIR = _cvarl.source_dir
mix_seed = _cvarl.mix_seed

__all__ = ["identify", "load_model", "Model", "Estimator", "env", "spaces", "mix_seed",
           "load_run", "Run", "image", "SOURCE_DIR"]
