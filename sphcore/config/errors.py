"""The error of a scene that cannot run."""


class SceneError(ValueError):
    """A scene that cannot run; the message names the file, the key path and what is wrong."""

    def __init__(self, source, key: str, what: str):
        self.source, self.key, self.what = str(source), key, what
        super().__init__(f"{source}: {key}: {what}" if key else f"{source}: {what}")
