# Type hints of the native module (crates/python); the public API is gaitlab/__init__.py.
from typing import Any, Callable, Dict, List, Optional, Tuple

__version__: str

class Error(Exception): ...
class UsageError(Error): ...
class ConfigError(UsageError): ...
class StoreError(Error): ...
class StoppedError(Error): ...

# callback(stage, label, done, total, failed)
_Callback = Optional[Callable[[str, str, int, int, int], Any]]
# (name, title, CSV text)
_Table = Tuple[str, str, str]

def trial(request: Dict[str, Any]) -> Dict[str, Any]: ...
def trials(requests: List[Dict[str, Any]], workers: Optional[int] = None) -> List[Dict[str, Any]]: ...
def store_info(path: str) -> Dict[str, Any]: ...
def export(path: str, table: str) -> str: ...
def dump(path: str) -> str: ...
def explore(
    config: str, store: Optional[str] = None, workers: Optional[int] = None, progress: _Callback = None
) -> str: ...
def sensitivity(
    store: str,
    contexts: Optional[str] = None,
    min_speed: Optional[float] = None,
    workers: Optional[int] = None,
    progress: _Callback = None,
) -> List[_Table]: ...
def adapt(
    store: str,
    context: str,
    requirements: str,
    naive: bool,
    c_s: Optional[int],
    c_d: Optional[float],
    mode: Optional[str],
    features: Optional[str],
    max_trials: int,
    min_speed: float,
    workers: Optional[int] = None,
    progress: _Callback = None,
) -> str: ...
def adapt_eval(
    store: str,
    unknown: str,
    requirements: List[str],
    reduced: Optional[str],
    oracle: bool,
    c_s: Optional[int],
    c_d: Optional[float],
    mode: Optional[str],
    features: Optional[str],
    zero_method: Optional[str],
    min_speed: float,
    max_trials: int,
    margin: float,
    neighbours: int,
    workers: Optional[int] = None,
    progress: _Callback = None,
) -> List[_Table]: ...
def _last_rust_seconds() -> float: ...
