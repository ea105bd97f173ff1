#!/usr/bin/python3
"""Check what a reader sees in an SVG plot, by rendering it with rsvg-convert.

usage: render_check.py [--curves N] [--allow-overlap-px P] FILE.svg [FILE.svg ...]
       render_check.py --self-test

Reports, one line per problem as `FILE: problem`:
  * text labels whose rendered boxes overlap by more than P px in both directions;
  * text cut by the page edge (box touching the border, or ink outside the page)
    or by a clip path (ink the clip hides);
  * with --curves N: fewer than N distinct curve colours, or two curve colours
    too close to tell apart.
Exit 0: all pass; 1: problems; 2: usage error, unreadable SVG, rsvg-convert missing
or failing.  Needs only python3 and numpy.
"""
import argparse, copy, itertools, math, os, re, shutil, subprocess, sys, tempfile, time
import xml.etree.ElementTree as ET
import zlib
import numpy as np

SVG_NS = 'http://www.w3.org/2000/svg'
ET.register_namespace('', SVG_NS)
ET.register_namespace('xlink', 'http://www.w3.org/1999/xlink')
# Elements whose children are not drawn where they stand (referenced, or resources).
RESOURCES = {'defs', 'clipPath', 'mask', 'pattern', 'marker', 'symbol', 'linearGradient',
             'radialGradient', 'filter', 'style', 'title', 'desc', 'metadata'}
CONTAINERS = {'svg', 'g', 'a', 'switch'}
PAD = 64                 # extra canvas around the page, to see ink that falls outside it
MIN_COLOUR_DIST = 40.0   # RGB distance below which two curve colours look the same


class Fatal(Exception):
    """Reported on stderr with exit status 2."""


def local(tag):
    return tag.rsplit('}', 1)[-1] if isinstance(tag, str) else ''


def add_style(el, decls):
    # Appended declarations win over earlier ones and over presentation attributes.
    el.set('style', (el.get('style', '').rstrip('; ') + ';' + decls).lstrip(';'))


# ---------------------------------------------------------------- PNG decoding
def decode_png(data):
    """8-bit RGB(A), non-interlaced PNG -> uint8 array (H, W, 4)."""
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise Fatal('rsvg-convert did not write a PNG')
    pos, idat = 8, []
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], 'big')
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b'IHDR':
            w, h = int.from_bytes(body[0:4], 'big'), int.from_bytes(body[4:8], 'big')
            depth, ctype, interlace = body[8], body[9], body[12]
        elif kind == b'IDAT':
            idat.append(body)
        pos += 12 + n
    if depth != 8 or ctype not in (2, 6) or interlace:
        raise Fatal(f'unsupported PNG (depth {depth}, colour type {ctype}, interlace {interlace})')
    ch = 4 if ctype == 6 else 3
    raw = np.frombuffer(zlib.decompress(b''.join(idat)), np.uint8).reshape(h, 1 + w * ch)
    ftype = raw[:, :1]                     # filter type of each row, against (h, ch) slices
    # Sub, Average and Paeth make each pixel depend on its left neighbour, so rows cannot
    # be vectorised; but pixel (r, c) needs only (r, c-1), (r-1, c), (r-1, c-1), so a whole
    # anti-diagonal r + c = d decodes at once.  Skewing rows (q[r+1, r+c+2] = pixel (r, c))
    # turns anti-diagonals into columns, so each step uses plain slices; the zero row and
    # columns supply the PNG's "outside the image is 0" rule.
    rows, cols = np.arange(h)[:, None], np.arange(w)[None, :]
    q = np.zeros((h + 1, h + w + 2, ch), np.int16)
    q[rows + 1, rows + cols + 2] = raw[:, 1:].reshape(h, w, ch)
    is_sub, is_up, is_avg, is_paeth = (ftype == k for k in (1, 2, 3, 4))
    for d in range(h + w - 1):
        lo, hi = max(0, d - w + 1), min(h, d + 1)          # rows that have a pixel on it
        a, b, c = q[lo + 1:hi + 1, d + 1], q[lo:hi, d + 1], q[lo:hi, d]
        pa, pb, pc = np.abs(b - c), np.abs(a - c), np.abs(a + b - 2 * c)
        paeth = np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, b, c))
        pred = (is_sub[lo:hi] * a + is_up[lo:hi] * b + is_avg[lo:hi] * ((a + b) >> 1)
                + is_paeth[lo:hi] * paeth)
        q[lo + 1:hi + 1, d + 2] += pred
        q[lo + 1:hi + 1, d + 2] &= 255
    img = q[rows + 1, rows + cols + 2].astype(np.uint8)
    if ch == 3:
        img = np.concatenate([img, np.full((h, w, 1), 255, np.uint8)], axis=2)
    return img


# ---------------------------------------------------------------- text rendering
def page_box(root):
    """(x, y, w, h) of the page in user units, which the renders map 1:1 to pixels."""
    vb = root.get('viewBox')
    if vb:
        return tuple(float(v) for v in re.split(r'[\s,]+', vb.strip()))
    units = {'': 1, 'px': 1, 'pt': 4 / 3, 'pc': 16, 'in': 96, 'mm': 96 / 25.4, 'cm': 96 / 2.54}
    size = []
    for attr in ('width', 'height'):
        m = re.fullmatch(r'\s*([\d.eE+-]+)\s*([a-z]*)\s*', root.get(attr, ''))
        if not m or m.group(2) not in units:
            raise Fatal(f'cannot tell the page size from {attr}={root.get(attr)!r}')
        size.append(float(m.group(1)) * units[m.group(2)])
    return (0.0, 0.0, size[0], size[1])


def texts_only(root):
    """Copy of the document with only its texts, text i+1 filled in colour #00..(i+1).

    The <g> nesting, transforms and clip paths around the texts stay as they are, so the
    texts land where they do in the real plot.  text-rendering:optimizeSpeed turns off
    antialiasing: every pixel is then wholly one text's colour (verified with rsvg-convert
    2.54: antialiased edges are partly transparent and, once un-premultiplied, off by a
    unit or two in RGB, and blend where texts overlap, so exact matching would fail)."""
    doc, labels = copy.deepcopy(root), []

    def strip(el):
        for child in list(el):
            tag = local(child.tag)
            if tag in RESOURCES:
                continue
            if tag == 'text':
                labels.append(' '.join(''.join(child.itertext()).split()))
                paint = (f'fill:#{len(labels):06x};fill-opacity:1;opacity:1;stroke:none;'
                         'text-rendering:optimizeSpeed;filter:none;mask:none')
                for part in child.iter():           # tspans may carry their own fill
                    add_style(part, paint)
            elif tag in CONTAINERS:
                add_style(child, 'opacity:1;filter:none;mask:none')
                strip(child)
            else:                                   # polyline, path, rect, image, use, ...
                el.remove(child)
    strip(doc)
    return doc, labels


def reverse_paint_order(el):
    # A text wholly under another leaves no pixel in document order; drawn in reverse
    # order it is on top, so the union of both renders shows every text in full.
    if local(el.tag) in CONTAINERS:
        el[:] = list(reversed(el))
        for child in el:
            reverse_paint_order(child)


def render(jobs, page):
    """For each (doc, pad): the text index (0 = none) of every pixel of doc rendered over
    page +/- pad.  The rsvg-convert runs go in parallel, through files so no pipe fills."""
    x, y, w, h = page
    with tempfile.TemporaryDirectory(prefix='render_check.') as tmp:
        procs = []
        for i, (doc, pad) in enumerate(jobs):
            doc = copy.deepcopy(doc)
            doc.set('viewBox', f'{x - pad} {y - pad} {w + 2 * pad} {h + 2 * pad}')
            doc.set('width', str(w + 2 * pad))
            doc.set('height', str(h + 2 * pad))
            src, out = os.path.join(tmp, f'{i}.svg'), os.path.join(tmp, f'{i}.png')
            ET.ElementTree(doc).write(src)
            procs.append((subprocess.Popen([RSVG, '-o', out, src], stderr=subprocess.PIPE), out))
        maps = []
        for proc, out in procs:
            err = proc.communicate()[1]
            if proc.returncode:
                raise Fatal('rsvg-convert failed: ' + err.decode(errors='replace').strip())
            with open(out, 'rb') as f:
                img = decode_png(f.read()).astype(np.int32)
            ids = (img[..., 0] << 16) | (img[..., 1] << 8) | img[..., 2]
            maps.append(np.where(img[..., 3] >= 128, ids, 0))
    return maps


def boxes(*maps):
    """{text index: (x0, y0, x1, y1)} over the pixels of all maps, inclusive."""
    ys, xs = np.concatenate([np.nonzero(m)[0] for m in maps]), np.concatenate([np.nonzero(m)[1] for m in maps])
    ks = np.concatenate([m[m != 0] for m in maps])
    out = {}
    for k in np.unique(ks):
        sel = ks == k
        out[int(k)] = (int(xs[sel].min()), int(ys[sel].min()), int(xs[sel].max()), int(ys[sel].max()))
    return out


def fmt(box, page):
    x0, y0, x1, y1 = box
    return f'[{x0 + page[0]:g},{y0 + page[1]:g}..{x1 + page[0]:g},{y1 + page[1]:g}]'


def check_texts(root, allow_px):
    page = page_box(root)
    doc, labels = texts_only(root)
    if not labels:
        return []
    rev = copy.deepcopy(doc)
    reverse_paint_order(rev)
    free = copy.deepcopy(doc)                        # no clip paths, canvas beyond the page
    for el in free.iter():
        add_style(el, 'clip-path:none')
    fwd, rev, unclipped = render([(doc, 0), (rev, 0), (free, PAD)], page)
    H, W = fwd.shape
    inner = unclipped[PAD:PAD + H, PAD:PAD + W]
    outside = unclipped.copy()
    outside[PAD:PAD + H, PAD:PAD + W] = 0
    n = len(labels) + 1
    # A pixel a text inks without clips but not with them is one a clip path hides (a text
    # above it could only hide it in both renders): so compare with the clipped render.
    hidden = np.bincount(inner[(inner != 0) & (inner != fwd)], minlength=n)
    beyond = np.bincount(outside[outside != 0], minlength=n)
    seen, full = boxes(fwd, rev), boxes(unclipped)
    problems = []
    for k, b in sorted(seen.items()):
        for j, c in sorted(seen.items()):
            if j <= k:
                continue
            ow, oh = min(b[2], c[2]) - max(b[0], c[0]) + 1, min(b[3], c[3]) - max(b[1], c[1]) + 1
            if ow > allow_px and oh > allow_px:
                both = ((fwd == k) & (rev == j)) | ((fwd == j) & (rev == k))
                problems.append(f'texts "{labels[k - 1]}" {fmt(b, page)} and "{labels[j - 1]}" '
                                f'{fmt(c, page)} overlap by {ow}x{oh} px '
                                f'({int(both.sum())} px of ink on ink)')
    for k in range(1, n):
        why = []
        b = seen.get(k)
        if b and (b[0] == 0 or b[1] == 0 or b[2] == W - 1 or b[3] == H - 1):
            why.append('touches the page edge')
        if beyond[k]:
            why.append(f'{beyond[k]} px of it fall outside the page')
        if hidden[k]:
            why.append(f'a clip path hides {hidden[k]} px of it')
        if why:
            x0, y0, x1, y1 = full[k]
            drawn = fmt((x0 - PAD, y0 - PAD, x1 - PAD, y1 - PAD), page)
            shown = fmt(b, page) if b else 'nothing'
            problems.append(f'text "{labels[k - 1]}" is cut: {", ".join(why)} '
                            f'(shown {shown} of {drawn})')
    return problems


# ---------------------------------------------------------------- curves
NAMED = {'black': (0, 0, 0), 'white': (255, 255, 255), 'red': (255, 0, 0), 'lime': (0, 255, 0),
         'green': (0, 128, 0), 'blue': (0, 0, 255), 'gray': (128, 128, 128), 'grey': (128, 128, 128)}


def parse_colour(text):
    """(r, g, b) or None for none, unknown names and paint servers."""
    t = (text or '').strip().lower()
    if re.fullmatch(r'#[0-9a-f]{6}', t):
        return tuple(int(t[i:i + 2], 16) for i in (1, 3, 5))
    if re.fullmatch(r'#[0-9a-f]{3}', t):
        return tuple(17 * int(ch, 16) for ch in t[1:])
    m = re.fullmatch(r'rgb\(([^)]*)\)', t)
    if m:
        parts = [p.strip() for p in m.group(1).split(',')]
        return tuple(round(float(p[:-1]) * 2.55) if p.endswith('%') else int(float(p)) for p in parts)
    return NAMED.get(t)


def curve_colours(root):
    """Distinct stroke colours of the unfilled polylines and paths with at least 3 points
    that are not black, white or grey (PLplot draws axes, ticks and grid lines in greys, and
    areas such as colour-bar cells as filled polylines, which are not curves)."""
    found = set()

    def walk(el, inherited):
        props = dict(inherited)
        props.update({k: el.get(k) for k in ('stroke', 'stroke-opacity', 'stroke-width', 'display',
                                             'fill', 'fill-opacity') if el.get(k) is not None})
        for decl in el.get('style', '').split(';'):
            if ':' in decl:
                key, val = decl.split(':', 1)
                props[key.strip()] = val.strip()
        tag = local(el.tag)
        if tag in RESOURCES or props.get('display') == 'none':
            return
        if tag in ('polyline', 'path'):
            numbers = re.findall(r'[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?',
                                 el.get('points' if tag == 'polyline' else 'd', ''))
            rgb = parse_colour(props.get('stroke'))
            visible = (float(props.get('stroke-opacity', 1)) > 0
                       and float(re.sub('[a-z%]+$', '', props.get('stroke-width', '1'))) > 0)
            filled = (props.get('fill', 'black') != 'none'      # SVG fills black by default
                      and float(props.get('fill-opacity', 1)) > 0)
            if (len(numbers) >= 6 and rgb and visible and not filled
                    and not rgb[0] == rgb[1] == rgb[2]):
                found.add(rgb)
        for child in el:
            walk(child, props)
    walk(root, {})
    return sorted(found)


def check_curves(root, need):
    colours = curve_colours(root)
    hexes = ['#%02X%02X%02X' % c for c in colours]
    problems = []
    if len(colours) < need:
        problems.append(f'only {len(colours)} distinct curve colour(s) '
                        f'({", ".join(hexes) or "none"}), expected at least {need}')
    for (a, ha), (b, hb) in itertools.combinations(zip(colours, hexes), 2):
        dist = math.dist(a, b)
        if dist < MIN_COLOUR_DIST:
            problems.append(f'curve colours {ha} and {hb} are too close to tell apart '
                            f'(RGB distance {dist:.1f} < {MIN_COLOUR_DIST:g})')
    return problems


def check_file(path, curves, allow_px):
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as err:
        raise Fatal(f'{path}: cannot read SVG: {err}')
    problems = check_texts(root, allow_px)
    if curves is not None:
        problems += check_curves(root, curves)
    return [f'{path}: {p}' for p in problems]


# ---------------------------------------------------------------- self-test
def self_test():
    # PLplot-like documents: a y-flipped group, texts with their own transform, a tspan
    # and the fill on a parent group.
    def svg(body):
        return ('<svg xmlns="http://www.w3.org/2000/svg" width="300pt" height="100pt" '
                'viewBox="0 0 300 100"><rect width="300" height="100" fill="#FFFFFF"/>'
                '<g transform="matrix(1 0 0 -1 0 100)">' + body + '</g></svg>')

    def text(x, y, s, extra=''):
        return (f'<g fill="#000000" {extra}><text font-size="20" transform="matrix(1 0 0 -1 {x} {y})">'
                f'<tspan font-family="sans-serif">{s}</tspan></text></g>')

    def line(colour, pts):
        return f'<polyline fill="none" stroke="{colour}" points="{pts}"/>'
    curve = '10,10 50,60 90,20'
    cases = [  # (name, body, --curves, expected problems as regular expressions)
        ('overlap', text(20, 50, 'Alpha') + text(40, 55, 'Beta'), None,
         [r'texts "Alpha" \[.*\] and "Beta" \[.*\] overlap by \d+x\d+ px']),
        ('separate', text(20, 50, 'Alpha') + text(180, 50, 'Beta'), None, []),
        ('edge', text(-15, 50, 'Edge') + text(150, 50, 'Inside'), None,
         [r'text "Edge" is cut: touches the page edge, \d+ px of it fall outside']),
        ('hidden', text(24, 50, 'i') + text(20, 50, '&#x2588;&#x2588;'), None,  # full blocks
         [r'texts "i" .* and "\u2588\u2588" .* overlap by \d+x\d+ px \(\d+ px of ink on ink']),
        ('clipped', '<clipPath id="c"><rect x="0" y="0" width="60" height="100"/></clipPath>'
         + text(40, 50, 'Clipped', 'clip-path="url(#c)"'), None,
         [r'text "Clipped" is cut: a clip path hides \d+ px']),
        ('curves', line('#0072B2', curve) + line('#D55E00', curve) + line('#D55E00', curve)
         + line('#C8C8C8', curve) + line('#000000', curve) + line('#009E73', '1,1 9,9')
         + line('#009E73', curve).replace('fill="none"', 'fill="#009E73"'), 3,
         [r'only 2 distinct curve colour\(s\) \(#0072B2, #D55E00\), expected at least 3']),
        ('close', line('#0072B2', curve) + line('#0A78B8', curve), 2,
         [r'curve colours #0072B2 and #0A78B8 are too close']),
    ]
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, body, curves, expect in cases:
            path = os.path.join(tmp, name + '.svg')
            with open(path, 'w') as f:
                f.write(svg(body))
            got = [p.split(': ', 1)[1] for p in check_file(path, curves, 0)]
            ok = len(got) == len(expect) and all(re.match(e, g) for e, g in zip(expect, got))
            failed += not ok
            print(f'{"ok  " if ok else "FAIL"} {name}' + ('' if ok else f': got {got}'))
    print('self-test ' + ('failed' if failed else 'passed'))
    return 1 if failed else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--curves', type=int, metavar='N', help='require N distinct curve colours')
    ap.add_argument('--allow-overlap-px', type=int, default=0, metavar='P',
                    help='ignore text boxes that overlap by at most P px (default 0)')
    ap.add_argument('--self-test', action='store_true', help='check the checker')
    ap.add_argument('files', nargs='*', metavar='FILE.svg')
    args = ap.parse_args()
    if args.self_test == bool(args.files):
        ap.error('give SVG files or --self-test')
    global RSVG
    RSVG = shutil.which('rsvg-convert') or '/usr/bin/rsvg-convert'
    try:
        if not os.access(RSVG, os.X_OK):
            raise Fatal('rsvg-convert not found (Debian package librsvg2-bin)')
        if args.self_test:
            return self_test()
        problems = []
        for path in args.files:
            problems += check_file(path, args.curves, args.allow_overlap_px)
    except Fatal as err:
        print(f'render_check: {err}', file=sys.stderr)
        return 2
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
