"""The arm's model taken out of the tool: C, NumPy, Octave, URDF, MJCF and a one-page sheet.

``python -m dynamics.export --params FILE.json --format F --out DIR`` writes one format's files; ``--from-urdf
FILE`` reads a planar 2R URDF back into the parameters. The code printers are fed the derivation's own
expressions (``dynamics.model.derivation`` written with the base parameters by
``dynamics.model.linear_form``), with the numbers put in as named constants: the exported model is the
tool's, not a second copy. What each format needs (the base parameters for code and sheet, each link's
mass and centre of mass for URDF and MJCF) is checked by ``model.Exportable`` before anything is written.
"""

from .formats import FORMATS, write
from .model import Exportable, ExportError

__all__ = ["FORMATS", "ExportError", "Exportable", "write"]
