"""Mean camber line extraction by the distance-field method (TU Delft report 20-3).

The public API is what this module exports; the stage modules behind it are private.

>>> import camberline
>>> result = camberline.extract_camber(camberline.naca("4412"))
>>> round(result.max_camber, 3), round(result.max_camber_at, 1)
(0.04, 0.4)
"""

# Imported lazily (as scikit-image does): a name's stage, with numpy, scipy and shapely, is
# imported when the name is first used, so that the command and the service can start their
# workers before their own heavy imports. The names and their stages are in __init__.pyi.
import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
