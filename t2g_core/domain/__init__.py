"""The domain's vocabulary, at the bottom of the package: object categories and parts
(``taxonomy``), the grasp vector and dataset layout (``schema``), instance splits
(``splits``) and the reproducible array file format (``npz_io``).

Every other subpackage may import it; it imports nothing of theirs.
"""
