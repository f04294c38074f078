"""Full reverse-diffusion loops: with the exact x0-predictor of Gaussian data the samples have the
data's moments; a tiny denoiser trained on two grasps returns those grasps; the DDPM and DDIM chains
against textbook loops; step counts and eta checked."""
import pytest
import torch
from torch import nn

from t2g_core.models.blocks import TransformerConfig
from t2g_core.models.condition import ConditionConfig
from t2g_core.models.diffusion.model import TextGraspDiff, TextGraspDiffConfig
from t2g_core.errors import InputError
from t2g_core.models.diffusion.sampler import sample
from t2g_core.models.diffusion.schedule import DiffusionSchedule
from t2g_core.models.grasp_codec import GraspNormalizer
from t2g_core.models.pointnet2 import PointNet2Config


MU = torch.linspace(-1.0, 1.0, 66)


class GaussianOracle(nn.Module):
    """E[g0 | g_t] for g0 ~ N(MU, I): MU + sqrt(abar_t) (g_t - sqrt(abar_t) MU), what a perfect network predicts."""

    def __init__(self):
        super().__init__()
        self.cfg = TextGraspDiffConfig()
        self.normalizer = GraspNormalizer()
        self.abar = DiffusionSchedule.from_config(self.cfg.schedule).alphas_cumprod.float()

    def forward(self, g_t, t, cond, cond_index=None):
        a = self.abar[t].sqrt().unsqueeze(-1)
        return MU + a * (g_t - a * MU)


@pytest.mark.parametrize("steps, eta, std_range", [(None, 1.0, (0.94, 1.02)), (25, 1.0, (0.82, 0.95)),
                                                  (None, 0.0, (0.95, 1.02)), (10, 0.0, (0.75, 0.9))])
def test_exact_predictor_samples_the_data_distribution(steps, eta, std_range):
    out = sample(GaussianOracle(), torch.zeros(1, 1, 1), 4000, generator=torch.Generator().manual_seed(0),
                 steps=steps, eta=eta)
    assert (out.mean(0) - MU).abs().max() < 0.08
    assert std_range[0] < out.std(0).mean().item() < std_range[1]


def _abar(steps=None):
    s = DiffusionSchedule.from_config(TextGraspDiffConfig().schedule)
    return s if steps is None else s.respaced(steps)


def test_all_steps_with_eta_one_is_the_ddpm_sampler():
    """Ho et al. 2020, algorithm 2 in its x0 form: mean of q(g_prev | g_t, g0), std sqrt(beta~_t), no noise at t = 0."""
    oracle, n = GaussianOracle(), 64
    s = _abar()
    abar = s.alphas_cumprod
    gen = torch.Generator().manual_seed(4)
    g = torch.randn(n, 66, generator=gen)
    for t in reversed(range(100)):
        prev = abar[t - 1] if t > 0 else torch.tensor(1.0, dtype=torch.float64)
        beta = 1 - abar[t] / prev
        g0 = oracle(g, torch.full((n,), t), None)
        mean = (prev.sqrt() * beta / (1 - abar[t])) * g0 + ((1 - beta).sqrt() * (1 - prev) / (1 - abar[t])) * g
        if t > 0:
            mean = mean + (beta * (1 - prev) / (1 - abar[t])).sqrt() * torch.randn(n, 66, generator=gen)
        g = mean.float()
    out = sample(oracle, torch.zeros(1, 1, 1), n, generator=torch.Generator().manual_seed(4), steps=100, eta=1.0)
    torch.testing.assert_close(out, g, rtol=0, atol=1e-4)
    same = sample(oracle, torch.zeros(1, 1, 1), n, generator=torch.Generator().manual_seed(4), steps=None, eta=1.0)
    assert torch.equal(out, same)  # steps = T is the unrespaced schedule


@pytest.mark.parametrize("steps", [100, 7, 1])
def test_eta_zero_is_the_ddim_update_and_uses_only_the_initial_noise(steps):
    """Song et al. 2021, eq. 12 with sigma = 0: g_prev = sqrt(abar_prev) g0 + sqrt(1 - abar_prev) eps."""
    oracle, n = GaussianOracle(), 32
    s = _abar(steps)
    gen = torch.Generator().manual_seed(9)
    g = torch.randn(n, 66, generator=gen)
    for i in reversed(range(len(s))):
        abar = s.alphas_cumprod[i]
        prev = s.alphas_cumprod[i - 1] if i > 0 else torch.tensor(1.0, dtype=torch.float64)
        g0 = oracle(g, s.timesteps[i].expand(n), None)
        eps = (g - abar.sqrt() * g0) / (1 - abar).sqrt()
        g = (prev.sqrt() * g0 + (1 - prev).sqrt() * eps).float()
    used = torch.Generator().manual_seed(9)
    out = sample(oracle, torch.zeros(1, 1, 1), n, generator=used, steps=steps)  # eta = 0 is the default
    torch.testing.assert_close(out, g, rtol=0, atol=1e-4)
    after_noise = torch.Generator().manual_seed(9)
    torch.randn(n, 66, generator=after_noise)
    assert torch.equal(used.get_state(), after_noise.get_state())  # nothing drawn after the initial noise


@pytest.mark.parametrize("steps", [0, 101, -3, 2.5, True, "10"])
def test_bad_step_counts_are_refused_with_the_range(steps):
    with pytest.raises(InputError, match=r"from 1 to 100"):
        sample(GaussianOracle(), torch.zeros(1, 1, 1), 2, steps=steps)


@pytest.mark.parametrize("eta", [-0.1, 1.5, float("nan"), None])
def test_bad_eta_is_refused(eta):
    with pytest.raises(InputError, match="eta"):
        sample(GaussianOracle(), torch.zeros(1, 1, 1), 2, steps=5, eta=eta)


@pytest.fixture(scope="module")
def trained():
    torch.manual_seed(0)
    cfg = TextGraspDiffConfig(
        condition=ConditionConfig(dim=32, point=PointNet2Config(sa1_centroids=16, sa1_k=4, sa2_centroids=4, sa2_k=4)),
        denoiser=TransformerConfig(dim=32, num_tokens=2, layers=1, heads=2),
    )
    model = TextGraspDiff(cfg)
    modes = torch.stack([torch.full((66,), 1.5), torch.full((66,), -1.5)])
    modes[1, ::2] = 0.5  # not mirror images of each other
    cond = torch.randn(1, 4, 32)
    schedule = DiffusionSchedule.from_config(cfg.schedule)
    opt = torch.optim.Adam(model.denoiser.parameters(), lr=5e-3)
    gen = torch.Generator().manual_seed(0)
    for _ in range(150):
        g0 = modes[torch.randint(0, 2, (64,), generator=gen)]
        t = torch.randint(0, 100, (64,), generator=gen)
        g_t = schedule.add_noise(g0, torch.randn(g0.shape, generator=gen), t)
        loss = (model(g_t, t, cond, torch.zeros(64, dtype=torch.long)) - g0).square().mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
    return model.eval(), cond, modes


def _nearest(samples, modes):
    d = torch.cdist(samples, modes) / modes.shape[1] ** 0.5  # RMS distance per dim
    return d.min(1).values, d.argmin(1)


@pytest.mark.parametrize("steps, eta", [(None, 1.0), (20, 1.0), (None, 0.0), (10, 0.0)])
def test_samples_land_on_the_training_grasps(trained, steps, eta):
    model, cond, modes = trained
    out = sample(model, cond, 64, generator=torch.Generator().manual_seed(1), steps=steps, eta=eta)
    assert out.shape == (64, 66)
    dist, which = _nearest(out, modes)
    assert dist.max() < 0.3, dist.max()  # the two grasps are 2.2 apart (RMS per dim)
    assert 0.15 < which.float().mean() < 0.85  # both grasps are drawn


@pytest.mark.parametrize("eta", [0.0, 1.0])
def test_sampling_is_deterministic_for_a_seed(trained, eta):
    model, cond, _ = trained
    a = sample(model, cond, 8, generator=torch.Generator().manual_seed(5), steps=10, eta=eta)
    b = sample(model, cond, 8, generator=torch.Generator().manual_seed(5), steps=10, eta=eta)
    c = sample(model, cond, 8, generator=torch.Generator().manual_seed(6), steps=10, eta=eta)
    assert torch.equal(a, b)
    assert not torch.equal(a, c)


def test_bad_condition_rows_are_rejected(trained):
    model, cond, _ = trained
    with pytest.raises(ValueError):
        sample(model, cond.expand(3, -1, -1), 5)


class ConditionOracle(GaussianOracle):
    """Predicts g0 = the condition's one number in every dim, whatever g_t: the chain ends on it."""

    def forward(self, g_t, t, cond, cond_index=None):
        rows = cond[:, 0, 0] if cond_index is None else cond[cond_index, 0, 0]
        return rows[:, None].expand(-1, 66) + 0 * g_t


@pytest.mark.parametrize("steps, eta", [(10, 0.0), (None, 1.0)])
def test_guidance_extrapolates_from_the_part_free_prediction(steps, eta):
    cond, null = torch.full((1, 1, 1), 2.0), torch.full((1, 1, 1), 0.5)
    kw = dict(steps=steps, eta=eta, generator=torch.Generator().manual_seed(0))
    plain = sample(ConditionOracle(), cond, 8, **kw)
    torch.testing.assert_close(plain, torch.full((8, 66), 2.0))
    guided = sample(ConditionOracle(), cond, 8, guidance=3.0, null_cond=null, **kw)
    torch.testing.assert_close(guided, torch.full((8, 66), 0.5 + 3.0 * (2.0 - 0.5)))  # u + w (c - u)
    part_free = sample(ConditionOracle(), cond, 8, guidance=0.0, null_cond=null, **kw)
    torch.testing.assert_close(part_free, torch.full((8, 66), 0.5))
    per_grasp = sample(ConditionOracle(), torch.arange(8.0).view(8, 1, 1), 8, guidance=2.0,
                       null_cond=torch.zeros(8, 1, 1), **kw)
    torch.testing.assert_close(per_grasp, (2.0 * torch.arange(8.0))[:, None].expand(8, 66))
    with pytest.raises(ValueError, match="null_cond"):
        sample(ConditionOracle(), cond, 8, guidance=2.0)
    with pytest.raises(InputError, match="guidance"):
        sample(ConditionOracle(), cond, 8, guidance=-1.0, null_cond=null)
