"""``course build``: the chapters as a static site (the book), optionally served on a loopback port."""
from __future__ import annotations

HELP = "Execute the chapters (through the cache) and build the course site under build/site/."


def add_arguments(parser):
    parser.add_argument("--out", default=None, help="output folder (default: build/site)")
    parser.add_argument("--jobs", type=int, default=2, help="chapters executed at once")
    parser.add_argument("--no-execute", action="store_true", help="render the stored notebooks as they are")
    parser.add_argument("--serve", action="store_true", help="then serve the site on 127.0.0.1 until Ctrl-C")
    parser.add_argument("--port", type=int, default=8000, help="port for --serve (0: any free port)")


def run(args):
    import time

    from tqdm import tqdm

    from course.site import SiteBuildError, SiteServer, SiteSourceError, build_site, chapter_paths

    started = time.monotonic()
    bar = tqdm(total=len(chapter_paths()), desc="chapters", unit="chapter")
    try:
        index = build_site(args.out, execute=not args.no_execute, jobs=args.jobs, progress=lambda _: bar.update())
    except (SiteBuildError, SiteSourceError) as exc:
        bar.close()
        print(f"course build: {exc}")
        return 1
    bar.close()
    print(f"site: {index} (built in {time.monotonic() - started:.1f} s)")
    if args.serve:
        server = SiteServer(index.parent, port=args.port)
        print(f"serving {index.parent} at {server.url} (Ctrl-C stops)", flush=True)
        server.serve_forever()
    return 0
