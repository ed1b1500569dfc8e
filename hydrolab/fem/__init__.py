"""The finite-element core: reference elements (one file each), quadrature, the
isoparametric map, element matrices and their assembly."""
