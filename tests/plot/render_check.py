#!/usr/bin/python3
"""Check what a reader sees in an SVG plot, by rendering it with rsvg-convert.

usage: render_check.py [--curves N] [--allow-overlap-px P] FILE.svg [FILE.svg ...]
       render_check.py --self-test

One line per problem, `FILE: problem`:
  * texts whose rendered boxes overlap by more than P px (default 0) in both directions;
  * text cut by the page edge (its box touches the border, or it inks outside the page)
    or by a clip path;
  * with --curves N: fewer than N distinct curve colours, or two curve colours too close
    to tell apart.
Exit 0: all pass; 1: problems; 2: usage error, unreadable SVG, rsvg-convert missing or
failing.  Needs python3 and numpy only.
"""
import argparse, copy, itertools, math, os, re, shutil, subprocess, sys, tempfile, zlib
import xml.etree.ElementTree as ET
import numpy as np

ET.register_namespace('', 'http://www.w3.org/2000/svg')
ET.register_namespace('xlink', 'http://www.w3.org/1999/xlink')
# Elements whose content is not drawn where it stands (referenced, or not graphics).
RESOURCES = {'defs', 'clipPath', 'mask', 'pattern', 'marker', 'symbol', 'linearGradient',
             'radialGradient', 'filter', 'style', 'title', 'desc', 'metadata'}
CONTAINERS = {'svg', 'g', 'a', 'switch'}
PAD = 64                # canvas added around the page, to see the ink that falls outside it
MIN_COLOUR_DIST = 40.0  # RGB distance below which two curve colours look the same
RSVG = shutil.which('rsvg-convert') or '/usr/bin/rsvg-convert'


class Fatal(Exception):
    """Reported on stderr, exit status 2."""


def local(tag):
    return tag.rsplit('}', 1)[-1]


def add_style(el, decls):
    # Declarations appended to style= win over earlier ones and over presentation attributes.
    el.set('style', (el.get('style', '').rstrip('; ') + ';' + decls).lstrip(';'))


def decode_png(data):
    """8-bit RGB or RGBA, non-interlaced PNG (what rsvg-convert writes) -> uint8 (H, W, 4)."""
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise Fatal('rsvg-convert did not write a PNG')
    pos, idat = 8, []
    while pos < len(data):
        n, kind = int.from_bytes(data[pos:pos + 4], 'big'), data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + n]
        if kind == b'IHDR':
            w, h = int.from_bytes(body[0:4], 'big'), int.from_bytes(body[4:8], 'big')
            depth, ctype, interlace = body[8], body[9], body[12]
        elif kind == b'IDAT':
            idat.append(body)
        pos += 12 + n
    if depth != 8 or ctype not in (2, 6) or interlace:
        raise Fatal(f'unsupported PNG: depth {depth}, colour type {ctype}, interlace {interlace}')
    ch = 4 if ctype == 6 else 3
    raw = np.frombuffer(zlib.decompress(b''.join(idat)), np.uint8).reshape(h, 1 + w * ch)
    # Sub, Average and Paeth make each pixel depend on its left neighbour, so a row cannot be
    # done at once; but pixel (r, c) needs only (r, c-1), (r-1, c) and (r-1, c-1), so a whole
    # anti-diagonal r + c = d can, whatever each row's filter.  Skewing the rows,
    # q[r+1, r+c+2] = pixel (r, c), makes anti-diagonals columns, reached by plain slices; the
    # zero row and columns are PNG's "bytes outside the image are 0".
    rows, cols = np.arange(h)[:, None], np.arange(w)[None, :]
    q = np.zeros((h + 1, h + w + 2, ch), np.int16)
    q[rows + 1, rows + cols + 2] = raw[:, 1:].reshape(h, w, ch)
    sub, up, avg, paeth = (raw[:, :1] == k for k in (1, 2, 3, 4))   # (h, 1): per row
    for d in range(h + w - 1):
        lo, hi = max(0, d - w + 1), min(h, d + 1)        # the rows with a pixel on diagonal d
        a, b, c = q[lo + 1:hi + 1, d + 1], q[lo:hi, d + 1], q[lo:hi, d]
        pa, pb, pc = np.abs(b - c), np.abs(a - c), np.abs(a + b - 2 * c)
        pae = np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, b, c))
        q[lo + 1:hi + 1, d + 2] += (sub[lo:hi] * a + up[lo:hi] * b
                                    + avg[lo:hi] * ((a + b) >> 1) + paeth[lo:hi] * pae)
        q[lo + 1:hi + 1, d + 2] &= 255
    img = q[rows + 1, rows + cols + 2].astype(np.uint8)
    return img if ch == 4 else np.dstack([img, np.full((h, w), 255, np.uint8)])


def texts_only(root):
    """Copy of the document with only its texts, text k drawn in colour k (#000001, ...).

    The <g> nesting, transforms and clip paths around each text stay, so it lands where it
    does in the plot.  text-rendering:optimizeSpeed turns antialiasing off, so each pixel is
    wholly one text's colour: with it on, rsvg-convert 2.54's edge pixels are partly
    transparent, off by a unit or two in RGB once un-premultiplied, and blend where two texts
    meet, so no exact colour would name their text."""
    doc, labels = copy.deepcopy(root), []

    def strip(el):
        for child in list(el):
            tag = local(child.tag)
            if tag == 'text':
                labels.append(' '.join(''.join(child.itertext()).split()))
                paint = (f'fill:#{len(labels):06x};fill-opacity:1;opacity:1;stroke:none;'
                         'text-rendering:optimizeSpeed;filter:none;mask:none')
                for part in child.iter():          # a tspan may have a fill of its own
                    add_style(part, paint)
            elif tag in CONTAINERS:                # group opacity would lower the alpha
                add_style(child, 'opacity:1;filter:none;mask:none')
                strip(child)
            elif tag not in RESOURCES:             # polyline, path, rect, image, use, ...
                el.remove(child)
    strip(doc)
    return doc, labels


def reverse_paint_order(el):
    # A text wholly under another has no pixel in document order; in reverse order it is on
    # top, so the two renders together show all of every text.
    if local(el.tag) in CONTAINERS:
        el[:] = list(reversed(el))
        for child in el:
            reverse_paint_order(child)


def render(jobs, page):
    """For each (doc, pad): the text number (0: none) of each pixel of doc drawn over the
    page grown by pad, 1 user unit a pixel.  The rsvg-convert runs go in parallel."""
    x, y, w, h = page
    with tempfile.TemporaryDirectory(prefix='render_check.') as tmp:
        procs = []
        for i, (doc, pad) in enumerate(jobs):
            doc = copy.deepcopy(doc)
            doc.attrib.update(viewBox=f'{x - pad} {y - pad} {w + 2 * pad} {h + 2 * pad}',
                              width=str(w + 2 * pad), height=str(h + 2 * pad))
            src, out = os.path.join(tmp, f'{i}.svg'), os.path.join(tmp, f'{i}.png')
            ET.ElementTree(doc).write(src)
            procs.append((subprocess.Popen([RSVG, '-o', out, src], stderr=subprocess.PIPE), out))
        done = [(proc.communicate()[1], proc.returncode, out) for proc, out in procs]
        maps = []
        for err, status, out in done:
            if status:
                raise Fatal('rsvg-convert failed: ' + err.decode(errors='replace').strip())
            with open(out, 'rb') as f:
                img = decode_png(f.read()).astype(np.int32)
            ids = (img[..., 0] << 16) | (img[..., 1] << 8) | img[..., 2]
            maps.append(np.where(img[..., 3] >= 128, ids, 0))
    return maps


def boxes(*maps):
    """{text number: (x0, y0, x1, y1)} of its pixels in all maps, inclusive."""
    ys, xs = (np.concatenate(v) for v in zip(*(np.nonzero(m) for m in maps)))
    ks = np.concatenate([m[m != 0] for m in maps])
    return {int(k): (int(xs[ks == k].min()), int(ys[ks == k].min()),
                     int(xs[ks == k].max()), int(ys[ks == k].max())) for k in np.unique(ks)}


def check_texts(root, allow_px):
    # The page in user units (without a viewBox, user units are px: only those accepted).
    vb = root.get('viewBox') or f"0 0 {root.get('width', '?')} {root.get('height', '?')}"
    try:
        page = tuple(float(v.removesuffix('px')) for v in re.split(r'[\s,]+', vb.strip()))
    except ValueError:
        raise Fatal(f'cannot tell the page size (viewBox {vb!r})') from None
    doc, labels = texts_only(root)
    if not labels:
        return []
    rev, free = copy.deepcopy(doc), copy.deepcopy(doc)
    reverse_paint_order(rev)
    for el in free.iter():
        add_style(el, 'clip-path:none')
    fwd, rev, free = render([(doc, 0), (rev, 0), (free, PAD)], page)
    H, W = fwd.shape
    inner, outside = free[PAD:PAD + H, PAD:PAD + W], free.copy()
    outside[PAD:PAD + H, PAD:PAD + W] = 0
    # Where text k inks without clips but not in the clipped render, a clip hides it: a text
    # on top of k there would cover it in both renders.
    hidden = np.bincount(inner[(inner != 0) & (inner != fwd)], minlength=len(labels) + 1)
    beyond = np.bincount(outside[outside != 0], minlength=len(labels) + 1)
    seen, drawn = boxes(fwd, rev), boxes(free)

    def fmt(b, shift=0):
        return f'[{b[0] - shift + page[0]:g},{b[1] - shift + page[1]:g}' \
               f'..{b[2] - shift + page[0]:g},{b[3] - shift + page[1]:g}]'
    problems = []
    for (k, b), (j, c) in itertools.combinations(sorted(seen.items()), 2):
        ow, oh = min(b[2], c[2]) - max(b[0], c[0]) + 1, min(b[3], c[3]) - max(b[1], c[1]) + 1
        if ow <= allow_px or oh <= allow_px:
            continue
        win = np.s_[b[1]:b[3] + 1, b[0]:b[2] + 1]
        if labels[k - 1] == labels[j - 1] and b == c and np.array_equal(fwd[win] == j, rev[win] == k):
            # the same raster twice: no clash to see, but a redrawn label (edges darker)
            problems.append(f'text "{labels[k - 1]}" {fmt(b)} is drawn twice, one copy on the other')
            continue
        ink = int((((fwd == k) & (rev == j)) | ((fwd == j) & (rev == k))).sum())
        problems.append(f'texts "{labels[k - 1]}" {fmt(b)} and "{labels[j - 1]}" {fmt(c)} '
                        f'overlap by {ow}x{oh} px ({ink} px of ink on ink)')
    for k in range(1, len(labels) + 1):
        b = seen.get(k)
        why = ['touches the page edge'] if b and (min(b[:2]) == 0 or b[2] == W - 1
                                                  or b[3] == H - 1) else []
        why += [f'{beyond[k]} px of it fall outside the page'] if beyond[k] else []
        why += [f'a clip path hides {hidden[k]} px of it'] if hidden[k] else []
        if why:
            problems.append(f'text "{labels[k - 1]}" is cut: {", ".join(why)} (shown '
                            f'{fmt(b) if b else "nothing"} of {fmt(drawn[k], PAD)})')
    return problems


def parse_colour(text):
    """(r, g, b); None for none, paint servers and colour names other than black/white."""
    t = {'black': '#000000', 'white': '#ffffff'}.get(text.strip().lower(), text.strip().lower())
    if re.fullmatch(r'#[0-9a-f]{3}', t):
        t = '#' + ''.join(2 * ch for ch in t[1:])
    if re.fullmatch(r'#[0-9a-f]{6}', t):
        return tuple(bytes.fromhex(t[1:]))
    m = re.fullmatch(r'rgb\(\s*(\d+)\s*,\s*(\d+)\s*,\s*(\d+)\s*\)', t)
    return tuple(int(v) for v in m.groups()) if m else None


def curve_colours(root):
    """Stroke colours of the unfilled polylines and paths of 3 points or more, but black,
    white and greys (PLplot's axes, ticks and grid), sorted.  Filled shapes are areas, not
    curves: PLplot draws colour-bar cells as filled 4-point polylines."""
    found = set()

    def walk(el, props):
        props = dict(props, **{k: el.get(k) for k in ('stroke', 'stroke-opacity', 'stroke-width',
                               'fill', 'fill-opacity', 'display') if el.get(k) is not None})
        props.update(tuple(s.strip() for s in decl.split(':', 1))
                     for decl in el.get('style', '').split(';') if ':' in decl)
        tag = local(el.tag)
        if tag in RESOURCES or props.get('display') == 'none':
            return
        if tag in ('polyline', 'path'):
            coords = re.findall(r'[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?',
                                el.get('points' if tag == 'polyline' else 'd', ''))
            rgb = parse_colour(props.get('stroke', 'none'))
            shown = (float(props.get('stroke-opacity', 1)) > 0
                     and float(re.sub('[a-z%]+$', '', props.get('stroke-width', '1'))) > 0)
            filled = props.get('fill', 'black') != 'none' and float(props.get('fill-opacity', 1)) > 0
            if len(coords) >= 6 and rgb and shown and not filled and len(set(rgb)) > 1:
                found.add(rgb)
        for child in el:
            walk(child, props)
    walk(root, {})
    return sorted(found)


def check_curves(root, need):
    colours = curve_colours(root)
    hexes = ['#%02X%02X%02X' % c for c in colours]
    problems = [f'only {len(colours)} distinct curve colour(s) ({", ".join(hexes) or "none"}), '
                f'expected at least {need}'] if len(colours) < need else []
    for (a, ha), (b, hb) in itertools.combinations(zip(colours, hexes), 2):
        if math.dist(a, b) < MIN_COLOUR_DIST:
            problems.append(f'curve colours {ha} and {hb} are too close to tell apart '
                            f'(RGB distance {math.dist(a, b):.1f} < {MIN_COLOUR_DIST:g})')
    return problems


def check_file(path, curves, allow_px):
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as err:
        raise Fatal(f'{path}: cannot read SVG: {err}') from None
    problems = check_texts(root, allow_px) + (check_curves(root, curves) if curves is not None else [])
    return [f'{path}: {p}' for p in problems]


def self_test():
    # Documents shaped like PLplot's: a y-flipped group, each text with its own transform,
    # a tspan, the fill on a parent group.
    def text(x, y, s, attrs=''):
        return (f'<g fill="#000000" {attrs}><text font-size="20" transform="matrix(1 0 0 -1 '
                f'{x} {y})"><tspan font-family="sans-serif">{s}</tspan></text></g>')

    def line(colour, pts='10,10 50,60 90,20', fill='none'):
        return f'<polyline fill="{fill}" stroke="{colour}" points="{pts}"/>'
    cases = [  # name, drawing, --curves, the problems expected (regular expressions)
        ('overlap', text(20, 50, 'Alpha') + text(40, 55, 'Beta'), None,
         [r'texts "Alpha" \[[-\d,.]+\] and "Beta" \[[-\d,.]+\] overlap by \d+x\d+ px']),
        ('separate', text(20, 50, 'Alpha') + text(180, 50, 'Beta'), None, []),
        ('twice', text(20, 50, 'Again') * 2, None, [r'text "Again" \[[-\d,.]+\] is drawn twice']),
        ('edge', text(-15, 50, 'Edge') + text(150, 50, 'Inside'), None,
         [r'text "Edge" is cut: touches the page edge, \d+ px of it fall outside the page']),
        ('hidden', text(24, 50, 'i') + text(20, 50, '&#x2588;&#x2588;'), None,   # full blocks
         [r'texts "i" .* and "\u2588\u2588" .* overlap by \d+x\d+ px \(\d+ px of ink on ink']),
        ('clipped', '<clipPath id="c"><rect width="60" height="100"/></clipPath>'
         + text(40, 50, 'Clipped', 'clip-path="url(#c)"'), None,
         [r'text "Clipped" is cut: a clip path hides \d+ px of it']),
        ('curves', line('#0072B2') + line('#D55E00') + line('#D55E00') + line('#C8C8C8')
         + line('#000000') + line('#009E73', '1,1 9,9') + line('#009E73', fill='#009E73'), 3,
         [r'only 2 distinct curve colour\(s\) \(#0072B2, #D55E00\), expected at least 3$']),
        ('close', line('#0072B2') + line('#0A78B8'), 2,
         [r'curve colours #0072B2 and #0A78B8 are too close to tell apart']),
    ]
    failed = 0
    with tempfile.TemporaryDirectory(prefix='render_check.') as tmp:
        for name, body, curves, expect in cases:
            path = os.path.join(tmp, name + '.svg')
            with open(path, 'w') as f:
                f.write('<svg xmlns="http://www.w3.org/2000/svg" width="300pt" height="100pt" '
                        'viewBox="0 0 300 100"><rect width="300" height="100" fill="#FFFFFF"/>'
                        f'<g transform="matrix(1 0 0 -1 0 100)">{body}</g></svg>')
            got = [p.split(': ', 1)[1] for p in check_file(path, curves, 0)]
            ok = len(got) == len(expect) and all(map(re.match, expect, got))
            failed += not ok
            print(('ok   ' if ok else 'FAIL ') + name + ('' if ok else f': got {got}'))
    print('self-test ' + ('failed' if failed else 'passed'))
    return 1 if failed else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--curves', type=int, metavar='N', help='require N distinct curve colours')
    ap.add_argument('--allow-overlap-px', type=int, default=0, metavar='P',
                    help='let text boxes overlap by up to P px (default 0)')
    ap.add_argument('--self-test', action='store_true', help='check the checker')
    ap.add_argument('files', nargs='*', metavar='FILE.svg')
    args = ap.parse_args()
    if args.self_test == bool(args.files):
        ap.error('give SVG files or --self-test')
    failed = False
    try:
        if not os.access(RSVG, os.X_OK):
            raise Fatal('rsvg-convert not found (Debian package librsvg2-bin)')
        if args.self_test:
            return self_test()
        for path in args.files:
            for problem in check_file(path, args.curves, args.allow_overlap_px):
                print(problem, flush=True)
                failed = True
    except Fatal as err:
        print(f'render_check: {err}', file=sys.stderr)
        return 2
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
