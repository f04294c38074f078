"""PointNet++ sampling, grouping and interpolation on tiny known inputs; encoder shapes."""
import torch

from t2g_core.models.pointnet2 import (
    PointNet2, PointNet2Config, ball_query, farthest_point_sample, gather_points, grouped_first_layer,
    three_nn_interpolate,
)


def test_fps_on_a_line_picks_the_extremes_then_the_middle():
    x = torch.tensor([[[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0], [3.0, 0, 0], [4.0, 0, 0]]])
    assert farthest_point_sample(x, 3).tolist() == [[0, 4, 2]]


def test_fps_is_batched_and_never_repeats_while_points_remain():
    torch.manual_seed(0)
    x = torch.randn(3, 50, 3)
    idx = farthest_point_sample(x, 50)
    for row in idx:
        assert sorted(row.tolist()) == list(range(50))
    # Each pick is the farthest from all earlier picks (checked directly on batch 1).
    sel = idx[1, :6].tolist()
    for i in range(1, 6):
        d = torch.cdist(x[1], x[1, sel[:i]]).min(-1).values
        assert d.argmax().item() == sel[i]


def test_ball_query_first_k_in_index_order_padded_with_first():
    x = torch.tensor([[[5.0, 0, 0], [0.1, 0, 0], [0.0, 0, 0], [0.2, 0, 0], [0.3, 0, 0], [9.0, 0, 0]]])
    centre = torch.tensor([[[0.0, 0, 0]]])
    assert ball_query(x, centre, radius=0.25, k=2).tolist() == [[[1, 2]]]
    assert ball_query(x, centre, radius=0.25, k=5).tolist() == [[[1, 2, 3, 1, 1]]]


def test_ball_query_empty_ball_falls_back_to_nearest_point():
    x = torch.tensor([[[1.0, 0, 0], [3.0, 0, 0], [0.5, 0, 0]]])
    centre = torch.tensor([[[0.0, 0, 0]]])
    assert ball_query(x, centre, radius=0.1, k=3).tolist() == [[[2, 2, 2]]]


def test_grouped_first_layer_equals_explicit_grouping():
    torch.manual_seed(1)
    xyz, feats = torch.randn(2, 20, 3), torch.randn(2, 20, 4)
    centres = gather_points(xyz, farthest_point_sample(xyz, 5))
    idx = ball_query(xyz, centres, 1.0, 6)
    layer = torch.nn.Linear(7, 8)
    local = (gather_points(xyz, idx) - centres.unsqueeze(2)) / 0.5
    explicit = layer(torch.cat([local, gather_points(feats, idx)], -1))
    assert torch.allclose(grouped_first_layer(layer, xyz, feats, centres, idx, radius=0.5), explicit, atol=1e-5)


def test_three_nn_interpolation_is_exact_on_coarse_points_and_convex_between():
    coarse = torch.tensor([[[0.0, 0, 0], [1.0, 0, 0], [5.0, 0, 0]]])
    f = torch.tensor([[[0.0], [1.0], [2.0]]])
    fine = torch.tensor([[[1.0, 0, 0], [0.5, 0, 0]]])
    out = three_nn_interpolate(fine, coarse, f)
    assert abs(out[0, 0, 0].item() - 1.0) < 1e-4
    assert 0.0 < out[0, 1, 0].item() < 1.0


def test_encoder_and_propagation_shapes_with_normals():
    cfg = PointNet2Config(use_normals=True, sa1_centroids=32, sa1_k=8, sa2_centroids=8, sa2_k=8)
    net = PointNet2(cfg, with_propagation=True, coarse_channels=16)
    pts = torch.randn(2, 100, 3) * 0.05
    nrm = torch.nn.functional.normalize(torch.randn(2, 100, 3), dim=-1)
    lv = net(pts, nrm)
    assert lv.xyz1.shape == (2, 32, 3) and lv.feats1.shape == (2, 32, cfg.sa1_widths[-1])
    assert lv.xyz2.shape == (2, 8, 3) and lv.feats2.shape == (2, 8, cfg.out_channels)
    per_point = net.propagate(lv, torch.randn(2, 8, 16))
    assert per_point.shape == (2, 100, cfg.fp_widths[-1])
    (per_point.sum() + lv.feats2.sum()).backward()
    assert all(p.grad is not None for p in net.parameters())


# The textbook forms the fast sampling and grouping must equal: one torch step per centroid over
# every point, and the ball's first k indices taken from all N distances at once.
def _reference_fps(xyz, m):
    b, n, _ = xyz.shape
    idx = torch.zeros(b, m, dtype=torch.long)
    nearest = torch.full((b, n), float("inf"), dtype=xyz.dtype)
    far = torch.zeros(b, 1, dtype=torch.long)
    for i in range(m):
        idx[:, i : i + 1] = far
        d = torch.zeros_like(nearest)
        for axis in xyz.permute(2, 0, 1):
            d += (axis - axis.gather(1, far)) ** 2
        nearest = torch.minimum(nearest, d)
        far = nearest.argmax(-1, keepdim=True)
    return idx


def _reference_ball_query(xyz, centres, radius, k):
    n = xyz.shape[1]
    d2 = ((centres.unsqueeze(2) - xyz.unsqueeze(1)) ** 2).sum(-1)
    key = torch.where(d2 < radius * radius, torch.arange(n), n)
    idx = key.sort(dim=-1).values[..., :k]
    if idx.shape[-1] < k:
        idx = torch.cat([idx, torch.full((*idx.shape[:-1], k - idx.shape[-1]), n)], -1)
    first = torch.where(idx[..., :1] < n, idx[..., :1], d2.argmin(-1, keepdim=True))
    return torch.where(idx < n, idx, first)


def _object_like_clouds(seed, b=4, n=2048):
    """Shuffled samples of a mug-sized cylinder with a thin rod (a handle) and a few stray points."""
    g = torch.Generator().manual_seed(seed)
    t = torch.rand(b, n, generator=g) * 6.2832
    z = torch.rand(b, n, generator=g) * 0.1
    body = torch.stack([0.04 * t.cos(), 0.04 * t.sin(), z], -1)
    rod = torch.stack([0.06 + 0.02 * torch.rand(b, n, generator=g), torch.zeros(b, n), z], -1)
    pts = torch.where((torch.rand(b, n, 1, generator=g) < 0.15), rod, body)
    pts[:, :3] += 0.5  # isolated points: balls that hold fewer than k
    return pts[:, torch.randperm(n, generator=g)]


def test_fps_equals_the_per_step_reference_on_object_clouds():
    for seed in range(3):
        pts = _object_like_clouds(seed)
        idx = farthest_point_sample(pts, 256)
        assert torch.equal(idx, _reference_fps(pts, 256))
        coarse = gather_points(pts, idx)
        assert torch.equal(farthest_point_sample(coarse, 64), _reference_fps(coarse, 64))
    dup = torch.cat([pts[:, :100]] * 3, 1)  # exact ties
    assert torch.equal(farthest_point_sample(dup, 120), _reference_fps(dup, 120))


def test_ball_query_equals_the_all_points_reference():
    for seed in range(3):
        pts = _object_like_clouds(seed)
        centres = gather_points(pts, farthest_point_sample(pts, 256))
        for radius, k, chunk in ((0.04, 16, 256), (0.08, 16, 100), (0.01, 32, 256), (0.002, 4, 512)):
            got = ball_query(pts, centres, radius, k, chunk=chunk)
            assert torch.equal(got, _reference_ball_query(pts, centres, radius, k)), (seed, radius, k)
    # Centres off the cloud (empty balls), k above N, one chunk per point.
    pts, far = torch.rand(2, 7, 3), torch.rand(2, 3, 3) + 2.0
    assert torch.equal(ball_query(pts, far, 0.1, 4, chunk=1), _reference_ball_query(pts, far, 0.1, 4))
    assert torch.equal(ball_query(pts, pts, 0.7, 10, chunk=2), _reference_ball_query(pts, pts, 0.7, 10))


def test_set_abstraction_pools_before_its_last_relu_with_the_same_values_and_gradients():
    from t2g_core.models.pointnet2 import SetAbstraction

    torch.manual_seed(3)
    sa = SetAbstraction(32, 0.05, 8, 3, (16, 32, 24))
    pts = _object_like_clouds(4, b=2, n=300)
    nrm = torch.nn.functional.normalize(torch.randn(2, 300, 3), dim=-1).requires_grad_()
    centres, out = sa(pts, nrm)
    idx = ball_query(pts, centres, sa.radius, sa.k)
    grouped = torch.relu(sa.rest(grouped_first_layer(sa.first, pts, nrm, centres, idx, sa.radius)))
    ref = sa.norm(grouped.amax(dim=2))  # the textbook order: ReLU on every neighbour, then the max
    torch.testing.assert_close(out, ref, rtol=0, atol=0)
    w = torch.randn_like(out)
    g_out = torch.autograd.grad((out * w).sum(), [nrm, *sa.parameters()])
    g_ref = torch.autograd.grad((ref * w).sum(), [nrm, *sa.parameters()])
    for a, b in zip(g_out, g_ref):
        torch.testing.assert_close(a, b, rtol=1e-6, atol=1e-7)
