"""A typed, dependency-free Python client of the Atelier rendering service.

    from atelier_client import Atelier
    png = Atelier("http://127.0.0.1:8080").render("knot.obj", style="cel", width=640, height=480)
"""
from .client import (OPERATIONS, Atelier, AtelierError, FileLike, Image, ModelDescription,
                     ModelList, ModelSummary, Operation, Styles)

__all__ = ["Atelier", "AtelierError", "Image", "Operation", "OPERATIONS", "ModelSummary",
           "ModelList", "ModelDescription", "Styles", "FileLike"]
__version__ = "1.0.0"
