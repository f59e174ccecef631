"""Modal analysis: right/left eigenvectors, real biorthonormal form (Section 4.2)."""

from .decomposition import ModalBasis, Mode, modal_basis

__all__ = ["ModalBasis", "Mode", "modal_basis"]
