"""Tables from data classes to the GPU classes that draw them, looked up along the MRO."""

from __future__ import annotations


class ClassTable:
    """Maps a data class (structure or quantity) to the class that renders it."""

    def __init__(self, what: str):
        self.what = what
        self._table: dict[type, type] = {}

    def register(self, data_cls: type):
        """Class decorator: use the decorated class for ``data_cls`` and its subclasses."""

        def wrap(gpu_cls: type) -> type:
            self._table[data_cls] = gpu_cls
            return gpu_cls

        return wrap

    def lookup(self, obj: object) -> type:
        for cls in type(obj).__mro__:
            if cls in self._table:
                return self._table[cls]
        raise TypeError(f"no {self.what} is registered for {type(obj).__name__}")
