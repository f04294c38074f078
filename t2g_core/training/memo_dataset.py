"""A dataset wrapper that computes each item once: for views that never change (validation)."""
from __future__ import annotations

from torch.utils.data import Dataset


class MemoDataset(Dataset):
    """Items of ``base`` (a ``GraspDataset`` or ``PartSegDataset``), each drawn on first use and then
    kept. ``set_epoch`` passes through; a new epoch forgets the kept items (they are drawn anew)."""

    def __init__(self, base: Dataset):
        self.base = base
        self.epoch = base.epoch
        self._items: dict[int, dict] = {}

    def set_epoch(self, epoch: int) -> None:
        if epoch != self.epoch:
            self._items.clear()
        self.base.set_epoch(epoch)
        self.epoch = epoch

    def __len__(self) -> int:
        return len(self.base)

    def __getitem__(self, index: int) -> dict:
        if index not in self._items:
            self._items[index] = self.base[index]
        return self._items[index]
