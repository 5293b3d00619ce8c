"""``course build``: the chapters as a static site."""
from __future__ import annotations

HELP = "Execute the chapters and render them into a static site under build/site/."


def add_arguments(parser):
    parser.add_argument("--out", default=None, help="output folder (default: build/site)")
    parser.add_argument("--jobs", type=int, default=2, help="chapters executed at once")
    parser.add_argument("--no-execute", action="store_true", help="render the stored notebooks as they are")


def run(args):
    from tqdm import tqdm

    from course.site import build_site, chapter_paths

    bar = tqdm(total=len(chapter_paths()), desc="chapters", unit="chapter")
    index = build_site(args.out, execute=not args.no_execute, jobs=args.jobs, progress=lambda _: bar.update())
    bar.close()
    print(f"site: {index}")
    return 0
