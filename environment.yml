# conda / Binder: the same packages as `make test`, then the package itself with pip.
name: hydrolab
channels:
  - conda-forge
dependencies:
  - python=3.11
  - numpy=2.4
  - scipy=1.17
  - sympy=1.14
  - matplotlib=3.11
  - pytest
  - pytest-xdist
  - nbval
  - ipykernel
  - nbconvert
  - nbformat
  - meshio
  - h5py
  - tqdm
  - ipywidgets
  - voila
  - jupyterlab
  - scikit-fem
  - pyamg
  - pip
  - pip:
      - qdldl
      - pypardiso
      - playwright
      - -e .
