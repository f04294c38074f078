"""Which dataset a checkpoint was trained on: its split files' hash, or else its build."""
from t2g_core.models.checkpoint import trained_on
from t2g_core.pipeline.checkpoints import checkpoint_path

MANIFEST = {"hash": "aaa", "build_key": "k1"}


def test_the_same_files_or_the_same_build_count_as_the_same_dataset():
    assert trained_on({"dataset_hash": "aaa"}, MANIFEST) is True
    # restored from the same bank on another CPU: other bits in the clouds, the same build
    assert trained_on({"dataset_hash": "bbb", "dataset_build_key": "k1"}, MANIFEST) is True
    assert trained_on({"dataset_hash": "bbb", "dataset_build_key": "k2"}, MANIFEST) is False
    assert trained_on({"dataset_hash": "bbb"}, MANIFEST) is False
    assert trained_on({"dataset_build_key": "k1"}, {"hash": "aaa"}) is False  # a manifest without a key
    assert trained_on({}, MANIFEST) is None


def test_the_shipped_models_record_the_build_they_were_trained_on():
    import torch

    for kind in ("diffusion", "diffusion_add", "segnet"):
        meta = torch.load(checkpoint_path(kind, None), map_location="cpu", weights_only=True)["meta"]
        assert len(meta["dataset_build_key"]) == 16 and meta["dataset_hash"], kind
