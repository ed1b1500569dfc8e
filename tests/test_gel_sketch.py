"""The sketch of a gel in its bath (notebook 01) shows what its labels say, where they say it:
the constituents inside the right regions, a network that is cross-linked, labels that point
at their own constituent, and the arrows of u and J·n where the model puts them."""
import matplotlib
import numpy as np
import pytest

matplotlib.use("agg")

from matplotlib.collections import LineCollection, PathCollection  # noqa: E402
from matplotlib.path import Path  # noqa: E402
from matplotlib.text import Annotation, Text  # noqa: E402

from hydrolab.course import gel_sketch  # noqa: E402


@pytest.fixture(scope="module")
def fig():
    import matplotlib.pyplot as plt
    f = gel_sketch.figure(c0=159.0)
    yield f
    plt.close(f)


def part(fig, gid, kind=object):
    found = [a for a in fig.findobj(lambda a: a.get_gid() == gid) if isinstance(a, kind)]
    assert found, gid
    return found


def points(fig, gid) -> np.ndarray:
    return np.vstack([c.get_offsets() for c in part(fig, gid, PathCollection)])


def region(fig, gid) -> Path:
    return Path(part(fig, gid)[0].get_xy())


def texts(fig) -> str:
    return "\n".join(t.get_text() for t in fig.findobj(Text))


def test_the_four_constituents_and_the_models_quantities_are_labelled(fig):
    said = texts(fig)
    for words in ("polymer network", "cross-link", "solvent", "mobile ions in the gel", "bath"):
        assert words in said, words
    for symbol in (r"\bar c = c_0 + c", r"\bar c_b = c_0 + c_b", "$c_0$ = 159 mol/m³",
                   r"$\mathbf{u}$: displacement", r"$\mathbf{J}\cdot\mathbf{n}$: flux of ions",
                   r"\mathbf{J} = -D\nabla c", "(mol/m³)"):
        assert symbol in said, symbol
    assert fig.dpi >= 100
    assert min(t.get_fontsize() for t in fig.findobj(Text) if t.get_text()) >= 8


def test_the_reference_concentration_is_written_only_when_given():
    import matplotlib.pyplot as plt
    f = gel_sketch.figure()
    assert "mol/m³: the reference" not in texts(f) and "$c_0$: the reference" in texts(f)
    plt.close(f)


def test_ions_are_in_the_gel_and_in_the_bath_outside_it(fig):
    gel, bath = region(fig, "gel"), region(fig, "bath")
    inside, outside = points(fig, "ions-gel"), points(fig, "ions-bath")
    assert len(inside) >= 8 and len(outside) >= 8
    assert gel.contains_points(inside).all()
    assert bath.contains_points(outside).all() and not gel.contains_points(outside).any()
    solvent = points(fig, "solvent")                       # the solvent fills both
    assert gel.contains_points(solvent).sum() >= 10 and (~gel.contains_points(solvent)).sum() >= 10
    assert bath.contains_points(solvent).all()


def test_the_network_is_one_cross_linked_body_inside_the_gel(fig):
    gel = region(fig, "gel")
    links = points(fig, "crosslinks")
    chains = [np.asarray(s) for c in part(fig, "chains", LineCollection) for s in c.get_segments()]
    assert all(gel.contains_points(ch).all() for ch in chains)
    # each chain starts at a cross-link; where it ends at another, the two are joined
    at = lambda p: np.flatnonzero(np.hypot(*(links - p).T) < 1e-9)
    starts = [at(ch[0]) for ch in chains]
    assert all(s.size == 1 for s in starts)
    degree = np.zeros(len(links), dtype=int)
    joined = {k: set() for k in range(len(links))}
    for ch, (a,) in zip(chains, starts):
        degree[a] += 1
        b = at(ch[-1])
        if b.size:
            degree[b[0]] += 1
            joined[a].add(int(b[0])), joined[int(b[0])].add(int(a))
    assert (degree >= 3).all()                           # a cross-link ties at least three chains
    seen, todo = set(), [0]                               # and they hold together: one network
    while todo:
        k = todo.pop()
        if k not in seen:
            seen.add(k), todo.extend(joined[k] - seen)
    assert seen == set(range(len(links)))


def test_each_label_points_at_its_own_constituent(fig):
    for gid in gel_sketch.LABELS:
        (label,) = part(fig, f"label-{gid}", Annotation)
        assert label.get_text() == gel_sketch.LABELS[gid]
        assert np.hypot(*(points(fig, gid) - np.asarray(label.xy)).T).min() < 1e-9, gid


def test_u_moves_the_network_outward_and_the_flux_crosses_the_surface_into_the_gel(fig):
    gel, ref = region(fig, "gel"), part(fig, "gel-reference")[0].get_xy()
    centre = ref.mean(axis=0)
    (u,) = part(fig, "u", Annotation)
    tail, head = np.asarray(u.xyann), np.asarray(u.xy)
    assert np.hypot(*(ref - tail).T).min() < 1e-9                     # on the reference outline
    assert np.hypot(*(gel.vertices - head).T).min() < 1e-9            # to the swollen one
    assert np.hypot(*(head - centre)) > np.hypot(*(tail - centre))    # outward: swelling
    flux = part(fig, "flux", Annotation)
    assert len(flux) >= 1
    for arrow in flux:
        assert not gel.contains_point(arrow.xyann) and gel.contains_point(arrow.xy)
