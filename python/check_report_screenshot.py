"""Opens `hashi report`'s report.html in headless Chromium and checks what it shows.

Usage: python3 python/check_report_screenshot.py PATH/TO/hashi

Runs the teaching example (examples/teaching-sprung-mass-beam.toml) into a temporary folder,
writes its report with `hashi report`, and with Chromium (the Debian package
`chromium-headless-shell`, or `chromium --headless`):

* dumps the DOM after rendering: the outputs table is there, with a row per output of
  summary.json whose data-value numbers are summary.json's, and the page has embedded images;
* takes a screenshot of the first 1280 x 1400 pixels: it is not blank (at least 5 % of the
  pixels are not white, at least 50 distinct colours) and it contains the rendered summary
  tables (pixels of the table header colour #e8eef5 cover at least 0.2 % of the screenshot).

The screenshot is decoded with the standard library only (zlib; 8-bit RGB or RGBA, no
interlacing: what Chromium writes).
"""
import json
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEADER_COLOUR = (0xE8, 0xEE, 0xF5)
WIDTH, HEIGHT = 1280, 1400


def chromium():
    for name in ["chromium-headless-shell", "chromium", "chromium-browser"]:
        path = shutil.which(name)
        if path:
            return [path] if name == "chromium-headless-shell" else [path, "--headless"]
    sys.exit("no Chromium: apt-get install chromium-headless-shell")


def decode_png(data):
    """Pixels of an 8-bit RGB/RGBA non-interlaced PNG as (width, height, rows of bytes, channels)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    position, idat, header = 8, b"", None
    while position < len(data):
        length, kind = struct.unpack(">I4s", data[position:position + 8])
        body = data[position + 8:position + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        position += 12 + length
    width, height, depth, colour_type, _, _, interlace = header
    assert depth == 8 and colour_type in (2, 6) and interlace == 0, header
    channels = 3 if colour_type == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        if kind == 1:
            for i in range(channels, stride):
                line[i] = (line[i] + line[i - channels]) & 255
        elif kind == 2:
            for i in range(stride):
                line[i] = (line[i] + previous[i]) & 255
        elif kind == 3:
            for i in range(stride):
                left = line[i - channels] if i >= channels else 0
                line[i] = (line[i] + ((left + previous[i]) >> 1)) & 255
        elif kind == 4:
            for i in range(stride):
                a = line[i - channels] if i >= channels else 0
                b = previous[i]
                c = previous[i - channels] if i >= channels else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                predictor = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + predictor) & 255
        rows.append(bytes(line))
        previous = line
    return width, height, rows, channels


def main():
    hashi = sys.argv[1]
    browser = chromium()
    with tempfile.TemporaryDirectory() as directory:
        out = Path(directory) / "run"
        subprocess.run([hashi, "run", str(ROOT / "examples" / "teaching-sprung-mass-beam.toml"), "--out", str(out)],
                       check=True, capture_output=True)
        subprocess.run([hashi, "report", str(out)], check=True, capture_output=True)
        page = (out / "report.html").as_uri()
        flags = ["--no-sandbox", "--disable-gpu", "--hide-scrollbars", f"--window-size={WIDTH},{HEIGHT}"]
        dom = subprocess.run(browser + flags + ["--dump-dom", page], check=True, capture_output=True,
                             text=True, timeout=120).stdout
        summary = json.loads((out / "summary.json").read_text())
        table = re.search(r'<table id="outputs">(.*?)</table>', dom, re.S)
        assert table, "no outputs table in the rendered page"
        for name, output in summary["outputs"].items():
            row = re.search(r'<tr><th scope="row">' + re.escape(name) + r"</th>(.*?)</tr>", table.group(1), re.S)
            assert row, f"no row for output {name}"
            shown = [float(v) for v in re.findall(r'data-value="([^"]+)"', row.group(1))]
            # The report's table shows the classic figures; the running levels (mtvv_m_per_s2,
            # vl_max_db), the modal_static_ratio and the affected_by_tension flag are in
            # summary.json but not yet in it.
            expected = [v for k, v in output.items() if isinstance(v, (int, float)) and not isinstance(v, bool)
                        and k not in ("dif_increment_ratio", "mtvv_m_per_s2", "vl_max_db", "modal_static_ratio")]
            assert shown == expected, (name, shown, expected)
        assert dom.count("data:image/png;base64,") >= 5, "fewer than 5 embedded plots"

        shot = Path(directory) / "screenshot.png"
        subprocess.run(browser + flags + [f"--screenshot={shot}", page], check=True, capture_output=True,
                       timeout=120)
        width, height, rows, channels = decode_png(shot.read_bytes())
        total, not_white, header, colours = width * height, 0, 0, set()
        for line in rows:
            for x in range(0, len(line), channels):
                pixel = (line[x], line[x + 1], line[x + 2])
                if pixel != (255, 255, 255):
                    not_white += 1
                    if pixel == HEADER_COLOUR:
                        header += 1
                    if len(colours) < 1000:
                        colours.add(pixel)
        print(f"screenshot {width} x {height}: {100 * not_white / total:.1f} % not white, "
              f"{len(colours)}{'+' if len(colours) >= 1000 else ''} colours, "
              f"table header colour on {100 * header / total:.2f} %")
        assert not_white >= 0.05 * total, "the screenshot is (nearly) blank"
        assert len(colours) >= 50, "the screenshot has too few colours to be a rendered page"
        assert header >= 0.002 * total, "the summary tables are not in the screenshot"
    print("report.html renders: summary table with summary.json's numbers, plots, non-blank screenshot")


if __name__ == "__main__":
    main()
