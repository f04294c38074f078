"""Log a node's outcome at the severity of its status (``OK``, ``WARN``, ``ERROR``)."""
from __future__ import annotations


def log_at(logger, level: str, text: str) -> None:
    """``text`` at info for ``OK``, warning for ``WARN``, error otherwise, on an rclpy logger.

    One call site per severity: rclpy refuses a severity change at the same call site.
    """
    if level == "OK":
        logger.info(text)
    elif level == "WARN":
        logger.warning(text)
    else:
        logger.error(text)
