"""``python -m camberline.service``: the HTTP server, as ``camber-service``."""

from .api.server import main

if __name__ == "__main__":
    main()
