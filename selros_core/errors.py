"""The one exception type the command line turns into a clear message."""


class SelrosError(Exception):
    """Bad input or configuration: the message names what is wrong and what would be valid."""


class SegmentationWarning(UserWarning):
    """A segmenter's note that its result may be wrong (a map of several rooms it could not split).

    Segmenters issue it with :func:`warnings.warn`; the pipeline adds its message to
    the run's warnings and ``selros segment`` prints it on stderr.
    """


def collect_segmentation_warnings(call, *args, **kwargs) -> tuple[object, list[str]]:
    """Run ``call(*args, **kwargs)`` and return its result with the messages of the SegmentationWarnings it issued."""
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SegmentationWarning)
        result = call(*args, **kwargs)
    messages = []
    for warning in caught:
        if issubclass(warning.category, SegmentationWarning):
            messages.append(str(warning.message))
        else:  # not ours to swallow
            warnings.warn_explicit(warning.message, warning.category, warning.filename, warning.lineno)
    return result, messages


def short_repr(value: object, width: int) -> str:
    """``repr(value)``, cut to ``width`` characters with ``...`` for error messages."""
    text = repr(value)
    return text if len(text) <= width else text[:width - 3] + "..."
