"""Method name → search function: the CLI looks methods up here, never in an if-chain.

Each method's module is imported when the method first runs (``explain`` with the default ``ihs``
never loads the A* or greedy code). To add a method, add its ``"name": _lazy("module")`` line;
the module's ``search(problem, k, heuristic)`` is the function.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

from helm_cli.search.problem import ExplanationProblem, SearchResult

SearchFunction = Callable[[ExplanationProblem, int, str], SearchResult]


def _lazy(module: str) -> SearchFunction:
    def search(problem: ExplanationProblem, k: int = 1, heuristic: str = "") -> SearchResult:
        function: SearchFunction = importlib.import_module(module).search
        return function(problem, k, heuristic)

    search.__qualname__ = search.__name__ = f"{module}.search"
    return search


METHODS: dict[str, SearchFunction] = {
    "ihs": _lazy("helm_cli.search.ihs"),
    "astar": _lazy("helm_cli.search.astar"),
    "blind": _lazy("helm_cli.search.blind"),
    "greedy": _lazy("helm_cli.search.greedy"),
}
DEFAULT_METHOD = "ihs"
# the names of helm_cli.search.astar.HEURISTICS, for option checking without importing A*
HEURISTIC_NAMES = ("hitting-set", "paper")
