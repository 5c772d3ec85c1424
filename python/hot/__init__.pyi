# Type stubs of the package hot (python/hot/__init__.py re-exports hot._hot and adds these).
from typing import Any, Optional

from ._hot import Error as Error, GeometryError as GeometryError, InputError as InputError, Mesh as Mesh
from ._hot import OptimizeResult as OptimizeResult, RegularTriangulation as RegularTriangulation
from ._hot import WeightResult as WeightResult, __version__ as __version__
from ._hot import cells as cells, d as d, dual_laplacian as dual_laplacian, dual_volumes as dual_volumes
from ._hot import energy as energy, hodge_star as hodge_star, improve_weights as improve_weights
from ._hot import optimize as optimize, primal_laplacian as primal_laplacian, primal_volumes as primal_volumes
from ._hot import read as read, regular_triangulation as regular_triangulation, simd_kernel as simd_kernel
from ._hot import weighted_circumcenters as weighted_circumcenters, write as write
from ._hot import set_threads as set_threads, threads as threads
from ._hot import write_dual as write_dual, write_mpas as write_mpas, Geometry as Geometry, dual as dual

def stats(mesh: Mesh, hot11: bool = False, metrics: bool = False, far_fraction: float = 0.005) -> dict[str, Any]: ...
def measure_features(domain: Any, mesh: Mesh, feature_angle: float = 60.0, features: str = "") -> dict[str, Any]: ...
def measure_sizing(mesh: Mesh, size: Any, bands: int = 5) -> dict[str, Any]: ...
def to_meshio(mesh: Mesh) -> Any: ...
def from_meshio(m: Any, weights: str = "weight", validate: bool = True) -> Mesh: ...
