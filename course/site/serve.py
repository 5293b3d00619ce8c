"""Serve a built site on a loopback port (search and the download buttons work as on a real host)."""
from __future__ import annotations

import functools
import http.server
import threading
from pathlib import Path

__all__ = ["SiteServer"]


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass


class SiteServer:
    """An HTTP server for a folder, bound to ``127.0.0.1`` only.

    Parameters
    ----------
    root : path-like
        The built site (the folder holding ``index.html``).
    port : int
        Port to bind; 0 picks a free one.
    quiet : bool
        Do not log each request to stderr.

    Examples
    --------
    >>> import tempfile, urllib.request
    >>> root = Path(tempfile.mkdtemp()); _ = (root / "index.html").write_text("hello")
    >>> with SiteServer(root) as server:
    ...     urllib.request.urlopen(server.url + "index.html").read()
    b'hello'
    """

    def __init__(self, root, port=0, quiet=True):
        self.root = Path(root)
        if not (self.root / "index.html").exists():
            raise FileNotFoundError(f"{self.root / 'index.html'} does not exist: build the site first (course build)")
        handler = functools.partial(_QuietHandler if quiet else http.server.SimpleHTTPRequestHandler,
                                    directory=str(self.root))
        self.httpd = http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
        self._thread = None

    @property
    def url(self):
        """``http://127.0.0.1:<port>/``, the address of the index."""
        return f"http://127.0.0.1:{self.httpd.server_address[1]}/"

    def start(self):
        """Serve from a background thread; return ``self``.

        Returns
        -------
        SiteServer

        Examples
        --------
        >>> import tempfile
        >>> root = Path(tempfile.mkdtemp()); _ = (root / "index.html").write_text("hi")
        >>> server = SiteServer(root).start(); server.url.startswith("http://127.0.0.1:"); server.stop()
        True
        """
        self._thread = threading.Thread(target=self.httpd.serve_forever, name="site-server", daemon=True)
        self._thread.start()
        return self

    def serve_forever(self):
        """Serve in this thread until interrupted (Ctrl-C).

        Returns
        -------
        None

        Examples
        --------
        >>> SiteServer.serve_forever.__name__   # blocks; used by ``course build --serve``
        'serve_forever'
        """
        try:
            self.httpd.serve_forever()
        except KeyboardInterrupt:
            pass
        finally:
            self.httpd.server_close()

    def stop(self):
        """Stop serving and close the socket.

        Returns
        -------
        None

        Examples
        --------
        >>> import tempfile
        >>> root = Path(tempfile.mkdtemp()); _ = (root / "index.html").write_text("hi")
        >>> SiteServer(root).start().stop()
        """
        if self._thread is not None:
            self.httpd.shutdown()
            self._thread.join()
            self._thread = None
        self.httpd.server_close()

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
