#!/usr/bin/env python3
"""Hostile-input battery for every hairvk command (issue 16, docs/robustness.md).

Usage: tools/hostile_battery.py build/hairvk [--preview] [-k TEXT]

Builds a directory of good and hostile files (a name with a space and
non-ASCII letters), runs each case under a 60 s timeout and checks: a
refusal exits 1..125 (never 4, the internal error) with a `hairvk: error:`
line and changes no file; an accepted case exits 0, and an EXR it wrote has
only finite pixels; nothing hangs or dies of a signal. --preview adds the
preview's cases (under xvfb-run); -k TEXT runs only the cases whose name
contains TEXT. Prints one line per case and exits 1 if any failed. It takes
minutes (some cases render, one reads a 6,000,000-row CSV), so it is run
by hand, not by ctest."""
import argparse, json, os, re, shutil, signal, stat, struct, subprocess, sys, tempfile, time

arguments = argparse.ArgumentParser(description=__doc__.splitlines()[0])
arguments.add_argument('hairvk')
arguments.add_argument('--preview', action='store_true')
arguments.add_argument('-k', dest='only', default='')
options = arguments.parse_args()
HAIRVK = os.path.abspath(options.hairvk)
PREVIEW = options.preview
ROOT = tempfile.mkdtemp(prefix='hostile battery ')
# Files too large to snapshot (sparse), outside ROOT.
LARGE = tempfile.mkdtemp(prefix='hostile battery large ')
D = os.path.join(ROOT, 'à tester')
OUT = os.path.join(ROOT, 'outputs')
os.makedirs(D)
os.makedirs(OUT)
failures = []
count = 0


def p(name):
    return os.path.join(D, name)


def write(name, data):
    with open(p(name), 'wb') as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def attr(name, typ, value):
    return name.encode() + b'\0' + typ.encode() + b'\0' + struct.pack('<i', len(value)) + value


def exr(width, height, channels, pixel, window=None, extra=b''):
    """An uncompressed scanline EXR of FLOAT channels; pixel(x, y, channel)."""
    channels = sorted(channels)
    chlist = b''.join(c.encode() + b'\0' + struct.pack('<iBBBBii', 2, 0, 0, 0, 0, 1, 1) for c in channels) + b'\0'
    w = window or (0, 0, width - 1, height - 1)
    h = b'\x76\x2f\x31\x01' + struct.pack('<I', 2)
    h += attr('channels', 'chlist', chlist) + attr('compression', 'compression', b'\0')
    h += attr('dataWindow', 'box2i', struct.pack('<iiii', *w)) + attr('displayWindow', 'box2i', struct.pack('<iiii', *w))
    h += attr('lineOrder', 'lineOrder', b'\0') + attr('pixelAspectRatio', 'float', struct.pack('<f', 1))
    h += attr('screenWindowCenter', 'v2f', struct.pack('<ff', 0, 0)) + attr('screenWindowWidth', 'float', struct.pack('<f', 1))
    h += extra + b'\0'
    rows = []
    for y in range(height):
        data = b''.join(struct.pack('<f', pixel(x, y, c)) for c in channels for x in range(width))
        rows.append(struct.pack('<ii', y + w[1], len(data)) + data)
    offsets, at = [], len(h) + 8 * height
    for r in rows:
        offsets.append(at)
        at += len(r)
    return h + b''.join(struct.pack('<Q', o) for o in offsets) + b''.join(rows)


def hdr(width, height, rgbe):
    return b'#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n' % (height, width) + bytes(rgbe) * (width * height)


def hair_file(strands=1, points=5, segments=4):
    header = b'HAIR' + struct.pack('<IIIIff3f', strands, points, 2, segments, 0.01, 0, 0.5, 0.5, 0.5)
    header += b'\0' * (128 - len(header))
    return header + b''.join(struct.pack('<fff', 0, 0.1 * i, 0) for i in range(points))


def snapshot():
    """Every entry under ROOT but OUT's: a regular file's hash, else its kind."""
    state = {}
    for base, dirs, files in os.walk(ROOT):
        if base.startswith(OUT):
            continue
        for name in dirs + files:
            path = os.path.join(base, name)
            st = os.lstat(path)
            if stat.S_ISREG(st.st_mode):
                with open(path, 'rb') as f:
                    state[path] = f.read()
            elif stat.S_ISLNK(st.st_mode):
                state[path] = 'link ' + os.readlink(path)
            else:
                state[path] = 'kind %o' % stat.S_IFMT(st.st_mode)
    return state


def non_finite_pixels(path):
    """Non-finite values in an EXR hairvk wrote, from `hairvk info`."""
    run = subprocess.run([HAIRVK, 'info', path], capture_output=True, text=True, timeout=60)
    if run.returncode != 0:
        return 'info failed: ' + run.stderr.strip()
    found = re.search(r'^non-finite\s+(\d+) of', run.stdout, re.M)
    if not found:
        return 'info printed no non-finite count'
    return '' if found.group(1) == '0' else found.group(0)


def case(name, args, expect='refuse', message='', wrapper=(), cwd=None, env=None, replaces=None):
    """expect: 'refuse' (exit 1..125 but 4, `hairvk: error:` and `message`),
    'accept' (exit 0), or 'either' (a documented acceptance or a refusal)."""
    global count
    if options.only not in name:
        return
    count += 1
    before = snapshot()
    shutil.rmtree(OUT)
    os.mkdir(OUT)
    start = time.time()
    try:
        run = subprocess.run(list(wrapper) + [HAIRVK] + args, capture_output=True, text=True, timeout=60, cwd=cwd or D,
                             env=env, stdin=subprocess.DEVNULL, errors='replace')
        rc, err = run.returncode, run.stderr
    except subprocess.TimeoutExpired as e:
        rc, err = 'hang', (e.stderr or b'').decode(errors='replace') if isinstance(e.stderr, bytes) else (e.stderr or '')
    seconds = time.time() - start
    problems = []
    if rc == 'hang':
        problems.append('hung past 60 s')
    elif rc < 0 or rc > 125:
        problems.append('died: exit %s' % rc)
    elif rc == 4:
        problems.append('internal error (exit 4)')
    elif expect == 'refuse' and rc == 0:
        problems.append('accepted (exit 0)')
    elif expect == 'accept' and rc != 0:
        problems.append('refused (exit %d)' % rc)
    if rc not in (0, 'hang') and not ('hairvk: error: ' in err or 'hairvk: Vulkan error: ' in err or 'hairvk: ' in err):
        problems.append('no hairvk: error: line')
    if expect == 'refuse' and message and message not in err:
        problems.append('message lacks %r' % message)
    if rc != 0 and 'render: pass' in err:
        problems.append('rendered before refusing')
    after = snapshot()
    changed = [k for k in before if after.get(k) != before[k]] + [k for k in after if k not in before]
    if changed and not (rc == 0 and changed == [replaces]):
        problems.append('changed ' + ', '.join(os.path.relpath(c, ROOT) for c in changed))
    if rc == 0:
        for out in os.listdir(OUT) + ([replaces] if replaces else []):
            if out.endswith('.exr'):
                bad = non_finite_pixels(os.path.join(OUT, out))
                if bad:
                    problems.append('wrote non-finite pixels with exit 0: ' + bad)
    first = err.strip().splitlines()[0] if err.strip() else ''
    status = 'FAIL' if problems else 'ok'
    print('%-4s %-46s exit %-4s %5.1fs %s%s' % (status, name, rc, seconds, first[:150],
                                               (' -- ' + '; '.join(problems)) if problems else ''))
    sys.stdout.flush()
    if problems:
        failures.append(name)
    # Put back what a case changed, so that the next starts clean.
    for k in sorted(changed, key=len, reverse=True):
        if os.path.isdir(k) and not os.path.islink(k):
            shutil.rmtree(k)
        elif os.path.lexists(k):
            os.remove(k)
    for k in sorted(changed, key=len):
        if k not in before:
            continue
        if isinstance(before[k], bytes):
            with open(k, 'wb') as f:
                f.write(before[k])
        elif before[k].startswith('link '):
            os.symlink(before[k][5:], k)
        elif before[k] == 'kind %o' % stat.S_IFIFO:
            os.mkfifo(k)
        elif before[k] == 'kind %o' % stat.S_IFDIR:
            os.mkdir(k)


def scene(**patch):
    s = {
        "camera": {"look_at": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0]}, "resolution": [4, 4]},
        "film": {"spp": 1},
        "lights": [{"type": "environment", "map": "sky.exr"},
                   {"type": "directional", "direction": [0, 1, 0], "irradiance": [1, 1, 1]}],
        "materials": {"hair": {"type": "hair", "sigma_a": [0.5, 0.5, 0.5]},
                      "grey": {"type": "diffuse", "reflectance": [0.5, 0.5, 0.5]}},
        "objects": [{"type": "hair", "file": "model.hair", "material": "hair"},
                    {"type": "mesh", "file": "mesh.obj", "material": "grey"}]}
    for pointer, value in patch.items():
        keys = pointer.split('__')
        node = s
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node[k]
        last = keys[-1]
        if isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return json.dumps(s)


def render(scene_name, *extra, out='out.exr'):
    return ['render', p(scene_name), '-o', os.path.join(OUT, out), '--device', 'cpu'] + list(extra)


# ---- fixtures
write('model.hair', hair_file())
write('mesh.obj', 'v -2 -1 -2\nv 2 -1 -2\nv 0 -1 2\nf 1 2 3\n')
write('sky.exr', exr(8, 4, 'RGB', lambda x, y, c: 1.0))
write('scene.json', scene())
LONG = 'n' * 300
os.mkfifo(p('fifo.json'))
os.mkfifo(p('fifo.hair'))
os.mkfifo(p('fifo.exr'))
os.mkfifo(p('fifo.csv'))
os.symlink('loop.json', p('loop.json'))
os.symlink('loop.hair', p('loop.hair'))
os.symlink('loop.obj', p('loop.obj'))
os.symlink('loop.exr', p('loop.exr'))
os.mkdir(p('dir.json'))
write('empty.json', '')
write('deep.json', '[' * 200000 + ']' * 200000)
write('deep_object.json', '{"a":' * 100000 + '1' + '}' * 100000)
with open('/bin/ls', 'rb') as f:
    write('binary.json', f.read()[:4096])
for n, patch in {
    'hair_fifo': {'objects__0__file': 'fifo.hair'},
    'hair_dev_zero': {'objects__0__file': '/dev/zero'},
    'hair_loop': {'objects__0__file': 'loop.hair'},
    'hair_long': {'objects__0__file': LONG + '.hair'},
    'hair_nul': {'objects__0__file': 'model.hair\u0000.junk'},
    'obj_loop': {'objects__1__file': 'loop.obj'},
    'obj_dev_zero': {'objects__1__file': '/dev/zero'},
    'obj_long': {'objects__1__file': LONG + '.obj'},
    'map_fifo': {'lights__0__map': 'fifo.exr'},
    'map_dev_zero': {'lights__0__map': '/dev/zero'},
    'map_loop': {'lights__0__map': 'loop.exr'},
    'map_long': {'lights__0__map': LONG + '.exr'},
    'map_luminance': {'lights__0__map': 'y.exr'},
    'map_red_only': {'lights__0__map': 'r.exr'},
    'map_nan': {'lights__0__map': 'nan.exr'},
    'map_3e38': {'lights__0__map': 'big.exr'},
    'map_hdr_1e38': {'lights__0__map': 'big.hdr'},
    'map_huge_header': {'lights__0__map': 'huge_header.exr'},
    'map_huge_hdr_header': {'lights__0__map': 'huge_header.hdr'},
    'map_negative_window': {'lights__0__map': 'negative_window.exr'},
    'map_scale_1e300': {'lights__0__scale': 1e300},
    'irradiance_1e300': {'lights__1__irradiance': [1e300, 1, 1]},
    'irradiance_3e38': {'lights__1__irradiance': [3e38, 3e38, 3e38]},
    'sun_tiny_cone': {'lights__1__angular_diameter_deg': 1e-30},
    'sphere_light_1e300': {'lights__1': {"type": "sphere", "center": [3, 3, 3], "radius": 1e-30, "radiance": [1e19, 1, 1]}},
    'generator_1e7x400': {'objects__0': {"type": "hair", "generator": {"type": "furball", "strands": 10000000, "points_per_strand": 400}, "material": "hair"}},
    'split_1e_300': {'objects__0__split_segments': 1, 'objects__0__radius': 1e-300},
    'split_1e_9': {'objects__0__split_segments': 1, 'objects__0__radius': 1e-9},
    'resolution_16384': {'camera__resolution': [16384, 16384]},
    'resolution_huge': {'camera__resolution': [4294967312, 16]},
    'spp_huge': {'film__spp': 4294967297},
    'seed_huge': {'film__seed': 18446744073709551616},
    'seed_negative': {'film__seed': -1},
    'film_output_scene': {'film__output': 'film_output_scene.json'},
    'radius_1e300': {'objects__0__radius': 1e300},
    'vfov_0': {'camera__vfov_deg': 0},
    'vfov_180': {'camera__vfov_deg': 180},
    'eye_is_target': {'camera__look_at': {"eye": [0, 0, 0], "target": [0, 0, 0], "up": [0, 1, 0]}},
    'up_along_view': {'camera__look_at': {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 0, 1]}},
    'eye_1e300': {'camera__look_at': {"eye": [0, 0, 1e300], "target": [0, 0, 0], "up": [0, 1, 0]}},
}.items():
    write(n + '.json', scene(**patch))
write('y.exr', exr(8, 4, 'Y', lambda x, y, c: 1.0))
write('r.exr', exr(8, 4, 'R', lambda x, y, c: 1.0))
write('nan.exr', exr(8, 4, 'RGB', lambda x, y, c: float('nan') if (x, y) == (1, 1) else 1.0))
write('big.exr', exr(8, 4, 'RGB', lambda x, y, c: 3e38))
write('big.hdr', hdr(8, 4, [255, 255, 255, 255]))
write('huge_header.exr', exr(8, 4, 'RGB', lambda x, y, c: 1.0)[:400].replace(
    attr('dataWindow', 'box2i', struct.pack('<iiii', 0, 0, 7, 3)),
    attr('dataWindow', 'box2i', struct.pack('<iiii', 0, 0, 16383, 16383))))
write('huge_header.hdr', b'#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 16384 +X 16384\n' +
      bytes([2, 2, 64, 0] + [128 + 127, 1] * 129 * 4 + [129, 1] * 4) * 16384)
write('negative_window.exr', exr(8, 4, 'RGB', lambda x, y, c: 1.0, window=(-2147483648, 0, 2147483647, 3)))
os.link(p('model.hair'), p('hardlink.exr'))
os.symlink('scene.json', p('scene_link.exr'))

# Good renders for merge, convert, info.
for seed in (1, 2):
    subprocess.run([HAIRVK, 'render', p('scene.json'), '-o', p('seed%d.exr' % seed), '--seed', str(seed)], check=True,
                   capture_output=True)
subprocess.run([HAIRVK, 'render', p('scene.json'), '-o', p('other_res.exr'), '--seed', '3', '--res', '4x2'], check=True,
               capture_output=True)
write('other.json', scene(film__spp=2))
subprocess.run([HAIRVK, 'render', p('other.json'), '-o', p('other_scene.exr'), '--seed', '4'], check=True,
               capture_output=True)
os.symlink('seed1.exr', p('seed1_link.exr'))
good = open(p('seed1.exr'), 'rb').read()
write('copy.exr', good)


def with_int_attribute(data, name, value):
    key = attr(name, 'int', b'')[:-0 or None]
    marker = name.encode() + b'\0int\0' + struct.pack('<i', 4)
    at = data.find(marker)
    assert at >= 0, name
    at += len(marker)
    return data[:at] + struct.pack('<i', value) + data[at + 4:]


write('spp_minus_1.exr', with_int_attribute(open(p('seed2.exr'), 'rb').read(), 'spp', -1))
write('spp_max_a.exr', with_int_attribute(open(p('seed1.exr'), 'rb').read(), 'spp', 2**31 - 1))
write('spp_max_b.exr', with_int_attribute(open(p('seed2.exr'), 'rb').read(), 'spp', 2**31 - 1))
write('truncated.exr', good[:len(good) // 2])
write('q.csv', 'wo_x,wo_y,wo_z,wi_x,wi_y,wi_z,h,eta,beta_m,beta_n,alpha_deg,sigma_a_r,sigma_a_g,sigma_a_b\n'
      '0,1,0,0,0,1,0.3,1.55,0.3,0.3,2,0.5,0.5,0.5\n')
header = subprocess.run([HAIRVK, 'bsdf', '--help'], capture_output=True, text=True).stdout
write('q_nul.csv', open(p('q.csv')).read().replace('0.5\n', '0.5\0' + '9\n', 1))
write('q_nan.csv', open(p('q.csv')).read().replace('0.3,1.55', 'nan,1.55'))
write('q_huge.csv', open(p('q.csv')).read().replace('0.3,1.55', '1e300,1e300'))
write('q_zero_dir.csv', open(p('q.csv')).read().replace('0,1,0,0,0,1', '0,0,0,0,0,0'))
write('q_tangent.csv', open(p('q.csv')).read().splitlines()[0] + '\n' +
      '-1,-7.84e-5,-2.67e-5,1,-5.91e-5,-1.55e-5,-1,2.5,0.01,1,2,0,0,0\n')
write('q_header_only.csv', open(p('q.csv')).read().splitlines()[0] + '\n')
write('q_empty.csv', '')
write('q_wide.csv', ','.join(['x'] * 1000000) + '\n')
os.mkdir(p('taken.exr'))

# ---- cases: render
case('render_scene_fifo', render('fifo.json'), message='not a regular file (a FIFO)')
case('render_scene_dev_zero', ['render', '/dev/zero', '-o', OUT + '/o.exr'], message='not a regular file')
case('render_scene_loop', render('loop.json'), message='Too many levels of symbolic links')
case('render_scene_long_name', render(LONG + '.json'), message='File name too long')
case('render_scene_dir', render('dir.json'), message='is a directory')
case('render_scene_missing', render('missing.json'), message='no such file')
case('render_scene_empty', render('empty.json'), message='malformed JSON')
case('render_scene_binary', render('binary.json'), message='malformed JSON')
case('render_scene_nested_200k', render('deep.json'))
case('render_scene_nested_objects_100k', render('deep_object.json'))
for n in ['hair_fifo', 'hair_dev_zero', 'hair_loop', 'hair_long', 'hair_nul', 'obj_loop', 'obj_dev_zero', 'obj_long',
          'map_fifo', 'map_dev_zero', 'map_loop', 'map_long', 'map_luminance', 'map_red_only', 'map_nan', 'map_3e38',
          'map_hdr_1e38', 'map_huge_header', 'map_huge_hdr_header', 'map_negative_window', 'map_scale_1e300',
          'irradiance_1e300', 'irradiance_3e38', 'sun_tiny_cone', 'sphere_light_1e300', 'generator_1e7x400',
          'split_1e_300', 'split_1e_9', 'resolution_16384', 'resolution_huge', 'spp_huge', 'seed_huge', 'seed_negative',
          'radius_1e300', 'vfov_0', 'vfov_180', 'eye_is_target', 'up_along_view', 'eye_1e300']:
    case('render_' + n, render(n + '.json'),
         expect='either' if n in ('radius_1e300', 'vfov_180', 'sphere_light_1e300') else 'refuse',
         message="the float renderer's limit for positions" if n == 'eye_1e300' else '')
write('film_output_scene.json', scene(film__output='film_output_scene.json'))
case('render_film_output_is_scene', ['render', p('film_output_scene.json'), '--device', 'cpu'])
write('scene.exr', scene())
case('render_o_onto_scene', ['render', p('scene.exr'), '-o', D + '/./scene.exr'], message='same file')
case('render_o_onto_map', ['render', p('scene.json'), '-o', p('sky.exr')], message='same file')
case('render_o_hardlink_of_hair', ['render', p('scene.json'), '-o', p('hardlink.exr')], message='same file')
case('render_o_symlink_to_scene', ['render', p('scene.json'), '-o', p('scene_link.exr')], message='same file')
case('render_o_fifo', ['render', p('scene.json'), '-o', p('fifo.exr')])
case('render_o_directory', ['render', p('scene.json'), '-o', p('taken.exr')], message='is a directory')
case('render_o_missing_dir', ['render', p('scene.json'), '-o', p('missing/o.exr')], message='does not exist')
case('render_o_long_name', ['render', p('scene.json'), '-o', os.path.join(OUT, LONG + '.exr')], message='more than the 255')
case('render_o_255_bytes', ['render', p('scene.json'), '-o', os.path.join(OUT, 'n' * 251 + '.exr')], expect='accept')
case('render_o_bad_extension', ['render', p('scene.json'), '-o', os.path.join(OUT, 'o.tiff')])
case('render_resume_onto_itself_fifo', render('scene.json', '--resume', p('fifo.exr')))
case('render_resume_dev_zero', render('scene.json', '--resume', '/dev/zero'), message='expected a checkpoint .exr')
case('render_resume_other_scene', render('scene.json', '--resume', p('other_scene.exr'), '--spp', '3'))
case('render_resume_spp_minus_1', render('scene.json', '--resume', p('spp_minus_1.exr'), '--spp', '3'),
     message='attribute "spp" is -1, not a sample count >= 1; cannot resume it')
for opt, value in [('--res', '4294967312x16'), ('--res', '16x4294967297'), ('--res', '0x4'), ('--res', '4x'),
                   ('--res', '16385x1'), ('--res', '99999999999999999999x4'), ('--res', '4x 4'), ('--res', '-4x4'),
                   ('--seed', '4294967296'), ('--seed', '-1'), ('--seed', '1e3'), ('--spp', '0'), ('--spp', '+4'),
                   ('--spp', '16777217'), ('--spp', ' 4'), ('--spp', '4 '), ('--threads', '-1'),
                   ('--threads', '100000'), ('--threads', '0x10'), ('--pool', '0'), ('--pool', '99999999999'),
                   ('--checkpoint', 'nan'), ('--checkpoint', '-1'), ('--checkpoint', '1e400'), ('--time-limit', 'nan'),
                   ('--time-limit', '-5'), ('--time-limit', 'inf'), ('--max-host-memory', 'nan'),
                   ('--max-host-memory', '-1'), ('--max-host-memory', '1e300'), ('--max-host-memory', '0'),
                   ('--aovs', 'bogus'), ('--aovs', ''), ('--aovs', 'alpha,alpha'), ('--precision', 'quad'),
                   ('--device', 'bogus'), ('--device', '')]:
    expect = 'either' if (opt, value) in [('--threads', '100000'), ('--max-host-memory', '1e300'),
                                          ('--time-limit', 'inf'), ('--aovs', 'alpha,alpha'), ('--aovs', '')] else 'refuse'
    case('render_%s_%s' % (opt.strip('-'), value.replace(' ', '_') or 'empty'), render('scene.json', opt, value), expect=expect)
case('render_good', render('scene.json'), expect='accept')
case('render_good_gpu', render('scene.json', '--device', 'gpu'), expect='accept')
case('render_unknown_option', render('scene.json', '--bogus'))
case('render_no_scene', ['render'])

# Interrupted renders: exit 128 + signal, the passes written, finite.
for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
    if options.only not in 'render_' + sig.name:
        continue
    count += 1
    out = os.path.join(OUT, 'interrupted.exr')
    if os.path.exists(out):
        os.remove(out)
    proc = subprocess.Popen([HAIRVK, 'render', p('scene.json'), '-o', out, '--spp', '1000000', '--res', '64x64'],
                            stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL)
    for line in proc.stderr:
        if 'render: pass' in line:
            break
    proc.send_signal(sig)
    try:
        rest = proc.communicate(timeout=60)[1]
        rc = proc.returncode
    except subprocess.TimeoutExpired:
        proc.kill()
        rc = 'hang'
    bad = non_finite_pixels(out) if os.path.exists(out) else 'nothing written'
    ok = rc == code and not bad
    print('%-4s %-46s exit %-4s %s' % ('ok' if ok else 'FAIL', 'render_' + sig.name, rc, bad))
    if not ok:
        failures.append('render_' + sig.name)

# ---- merge
case('merge_input_fifo', ['merge', p('seed1.exr'), p('fifo.exr'), '-o', OUT + '/m.exr'], message='not a regular file (a FIFO)')
case('merge_input_dev_zero', ['merge', p('seed1.exr'), '/dev/zero', '-o', OUT + '/m.exr'], message='not a regular file')
case('merge_input_loop', ['merge', p('seed1.exr'), p('loop.exr'), '-o', OUT + '/m.exr'], message='Too many levels')
case('merge_input_long', ['merge', p('seed1.exr'), p(LONG + '.exr'), '-o', OUT + '/m.exr'], message='File name too long')
case('merge_same_file_twice', ['merge', p('seed1.exr'), D + '/./seed1.exr', '-o', OUT + '/m.exr'], message='given twice')
case('merge_copy_repeated_seed', ['merge', p('seed1.exr'), p('copy.exr'), '-o', OUT + '/m.exr'], message='seed')
case('merge_other_scene', ['merge', p('seed1.exr'), p('other_scene.exr'), '-o', OUT + '/m.exr'], message='another scene')
case('merge_other_size', ['merge', p('seed1.exr'), p('other_res.exr'), '-o', OUT + '/m.exr'], message='another scene')
case('merge_red_only', ['merge', p('seed1.exr'), p('r.exr'), '-o', OUT + '/m.exr'])
case('merge_luminance_only', ['merge', p('seed1.exr'), p('y.exr'), '-o', OUT + '/m.exr'])
case('merge_spp_minus_1', ['merge', p('seed1.exr'), p('spp_minus_1.exr'), '-o', OUT + '/m.exr'], message='-1')
case('merge_spp_sum_overflows', ['merge', p('spp_max_a.exr'), p('spp_max_b.exr'), '-o', OUT + '/m.exr'])
case('merge_truncated', ['merge', p('seed1.exr'), p('truncated.exr'), '-o', OUT + '/m.exr'])
case('merge_nan_pixels', ['merge', p('seed1.exr'), p('nan.exr'), '-o', OUT + '/m.exr'])
case('merge_output_is_input', ['merge', p('seed1.exr'), p('seed2.exr'), '-o', p('seed1.exr')], message='same file')
case('merge_output_symlink_to_input', ['merge', p('seed1.exr'), p('seed2.exr'), '-o', p('seed1_link.exr')],
     message='same file')
case('merge_output_symlink_elsewhere', ['merge', p('seed1.exr'), p('seed2.exr'), '-o', p('scene_link.exr')],
     expect='either', replaces=p('scene_link.exr'))
case('merge_output_missing_dir', ['merge', p('seed1.exr'), p('seed2.exr'), '-o', p('missing/m.exr')], message='does not exist')
case('merge_output_png', ['merge', p('seed1.exr'), p('seed2.exr'), '-o', OUT + '/m.png'], expect='either')
case('merge_one_input', ['merge', p('seed1.exr'), '-o', OUT + '/m.exr'], expect='either')
case('merge_no_input', ['merge', '-o', OUT + '/m.exr'])
case('merge_map_not_a_render', ['merge', p('sky.exr'), p('seed1.exr'), '-o', OUT + '/m.exr'])
case('merge_good', ['merge', p('seed1.exr'), p('seed2.exr'), '-o', OUT + '/m.exr'], expect='accept')

# ---- bsdf
case('bsdf_in_fifo', ['bsdf', '--in', p('fifo.csv'), '--out', OUT + '/r.csv'], message='not a regular file (a FIFO)')
case('bsdf_in_dev_zero', ['bsdf', '--in', '/dev/zero', '--out', OUT + '/r.csv'], message='not a regular file')
case('bsdf_in_nul', ['bsdf', '--in', p('q_nul.csv'), '--out', OUT + '/r.csv'], message='is not a number')
case('bsdf_in_nan', ['bsdf', '--in', p('q_nan.csv'), '--out', OUT + '/r.csv'])
case('bsdf_in_1e300', ['bsdf', '--in', p('q_huge.csv'), '--out', OUT + '/r.csv'])
case('bsdf_in_zero_direction', ['bsdf', '--in', p('q_zero_dir.csv'), '--out', OUT + '/r.csv'])
case('bsdf_in_header_only', ['bsdf', '--in', p('q_header_only.csv'), '--out', OUT + '/r.csv'], expect='either')
case('bsdf_in_empty', ['bsdf', '--in', p('q_empty.csv'), '--out', OUT + '/r.csv'])
case('bsdf_in_million_columns', ['bsdf', '--in', p('q_wide.csv'), '--out', OUT + '/r.csv'])
case('bsdf_out_is_in', ['bsdf', '--in', p('q.csv'), '--out', D + '/./q.csv'], message='same file')
case('bsdf_out_missing_dir', ['bsdf', '--in', p('q.csv'), '--out', p('missing/r.csv')], message='does not exist')
case('bsdf_precision_bogus', ['bsdf', '--in', p('q.csv'), '--out', OUT + '/r.csv', '--precision', 'half'])
case('bsdf_good', ['bsdf', '--in', p('q.csv'), '--out', OUT + '/r.csv'], expect='accept')
for device in ('cpu', 'gpu'):
    for precision in ('float', 'double'):
        if device == 'gpu' and precision == 'double' or options.only not in 'bsdf_near_tangent':
            continue
        out = OUT + '/tangent_%s_%s.csv' % (device, precision)
        run = subprocess.run([HAIRVK, 'bsdf', '--in', p('q_tangent.csv'), '--out', out, '--device', device,
                              '--precision', precision], capture_output=True, text=True, timeout=60)
        count += 1
        rows = open(out).read().splitlines() if run.returncode == 0 else []
        cols = dict(zip(rows[0].split(','), rows[1].split(','))) if len(rows) > 1 else {}
        fs = [float(cols[k]) for k in cols if k.startswith('f_')]
        pdf = float(cols.get('pdf', 'nan'))
        ok = run.returncode == 0 and fs and max(fs) < 1e-10 and pdf < 1e-15
        print('%-4s %-46s exit %-4s f %s pdf %s' % ('ok' if ok else 'FAIL', 'bsdf_near_tangent_%s_%s' % (device, precision),
                                                    run.returncode, fs, pdf))
        if not ok:
            failures.append('bsdf_near_tangent_%s_%s' % (device, precision))

# ---- tradeoff
case('tradeoff_o_missing_dir', ['tradeoff', p('scene.json'), '--knobs', 'spp', '--device', 'cpu', '-o', p('missing/t.csv')],
     message='does not exist')
case('tradeoff_o_onto_scene', ['tradeoff', p('scene.json'), '--knobs', 'spp', '--device', 'cpu', '-o', p('scene.json')],
     message='same file')
case('tradeoff_images_missing_dir', ['tradeoff', p('scene.json'), '--knobs', 'spp', '--device', 'cpu', '--images',
                                     OUT + '/missing/dir', '-o', OUT + '/t.csv'], expect='either')
case('tradeoff_images_a_file', ['tradeoff', p('scene.json'), '--knobs', 'spp', '--device', 'cpu', '--images',
                                p('scene.json'), '-o', OUT + '/t.csv'])
case('tradeoff_knob_unknown', ['tradeoff', p('scene.json'), '--knobs', 'bogus', '-o', OUT + '/t.csv'])
case('tradeoff_knobs_empty', ['tradeoff', p('scene.json'), '--knobs', '', '-o', OUT + '/t.csv'])
case('tradeoff_reference_spp_0', ['tradeoff', p('scene.json'), '--reference-spp', '0', '-o', OUT + '/t.csv'])
case('tradeoff_res_wraps', ['tradeoff', p('scene.json'), '--res', '4294967312x16', '-o', OUT + '/t.csv'])
case('tradeoff_scene_fifo', ['tradeoff', p('fifo.json'), '-o', OUT + '/t.csv'])
case('tradeoff_scene_map_3e38', ['tradeoff', p('map_3e38.json'), '--knobs', 'spp', '--device', 'cpu', '-o', OUT + '/t.csv'])
case('tradeoff_o_long_name', ['tradeoff', p('scene.json'), '-o', os.path.join(OUT, LONG + '.csv')])

# ---- convert
case('convert_in_fifo', ['convert', p('fifo.exr'), OUT + '/c.png'], message='not a regular file (a FIFO)')
case('convert_in_dev_zero', ['convert', '/dev/zero', OUT + '/c.png'])
case('convert_in_loop', ['convert', p('loop.exr'), OUT + '/c.png'])
case('convert_in_luminance', ['convert', p('y.exr'), OUT + '/c.png'])
case('convert_in_huge_header', ['convert', p('huge_header.exr'), OUT + '/c.png'])
case('convert_out_symlink_to_in', ['convert', p('scene_link.exr'), p('scene_link.exr')])
case('convert_out_onto_in', ['convert', p('seed1.exr'), D + '/./seed1.exr'])
case('convert_out_missing_dir', ['convert', p('seed1.exr'), p('missing/c.png')], message='does not exist')
case('convert_out_long_name', ['convert', p('seed1.exr'), os.path.join(OUT, LONG + '.png')])
case('convert_exposure_nan', ['convert', p('seed1.exr'), OUT + '/c.png', '--exposure', 'nan'])
case('convert_exposure_1e300', ['convert', p('seed1.exr'), OUT + '/c.png', '--exposure', '1e300'], expect='either')
case('convert_nan_pixels', ['convert', p('nan.exr'), OUT + '/c.png'], expect='either')
case('convert_good', ['convert', p('seed1.exr'), OUT + '/c.png'], expect='accept')

# ---- info
case('info_fifo', ['info', p('fifo.exr')])
case('info_dev_zero', ['info', '/dev/zero'], message='not a regular file')
case('info_loop', ['info', p('loop.exr')])
case('info_long_name', ['info', p(LONG + '.exr')])
case('info_directory', ['info', p('taken.exr')])
case('info_truncated', ['info', p('truncated.exr')])
case('info_huge_header', ['info', p('huge_header.exr')])
case('info_negative_window', ['info', p('negative_window.exr')])
case('info_luminance', ['info', p('y.exr')], expect='accept')
case('info_good', ['info', p('seed1.exr')], expect='accept')

# ---- bench
case('bench_trace_fifo', ['bench', 'trace', p('fifo.hair')])
case('bench_trace_dev_zero', ['bench', 'trace', '/dev/zero'])
case('bench_trace_loop', ['bench', 'trace', p('loop.hair')])
case('bench_trace_strands_huge', ['bench', 'trace', 'furball', '--strands', '1000000000000'])
case('bench_trace_strands_1e8', ['bench', 'trace', 'furball', '--strands', '100000000', '--segments', '1000'])
case('bench_trace_cubic_depth_11', ['bench', 'trace', 'furball', '--cubic-depth', '11'])
case('bench_trace_tolerance_nan', ['bench', 'trace', 'furball', '--cubic-tolerance', 'nan'])
case('bench_render_scene_fifo', ['bench', 'render', '--scene', p('fifo.json')])
case('bench_render_scenes_missing', ['bench', 'render', '--scenes', p('missing')])
case('bench_render_res_wraps', ['bench', 'render', '--res', '4294967312x16', '--scene', p('scene.json')])
case('bench_render_scene_generator_1e7', ['bench', 'render', '--scene', p('generator_1e7x400.json')])
case('bench_bsdf_count_huge', ['bench', 'bsdf', '--count', '1000000000000'])
case('bench_bsdf_count_0', ['bench', 'bsdf', '--count', '0'])
case('bench_unknown', ['bench', 'bogus'])

# ---- preview (a display: xvfb-run)
if PREVIEW:
    x = ('xvfb-run', '-a')
    case('preview_scene_fifo', ['preview', p('fifo.json'), '--frames', '1'], wrapper=x)
    case('preview_scene_generator_1e7', ['preview', p('generator_1e7x400.json'), '--frames', '1'], wrapper=x)
    case('preview_map_huge_header', ['preview', p('map_huge_header.json'), '--frames', '1'], wrapper=x)
    case('preview_save_onto_scene', ['preview', p('scene.exr'), '--frames', '1', '--save', p('scene.exr')], wrapper=x)
    case('preview_save_onto_map', ['preview', p('scene.json'), '--frames', '1', '--save', p('sky.exr')], wrapper=x)
    case('preview_save_missing_dir', ['preview', p('scene.json'), '--frames', '1', '--save', p('missing/s.exr')], wrapper=x)
    case('preview_res_wraps', ['preview', p('scene.json'), '--frames', '1', '--res', '4294967312x16'], wrapper=x)
    case('preview_frames_negative', ['preview', p('scene.json'), '--frames', '-1'], wrapper=x)
    case('preview_map_3e38', ['preview', p('map_3e38.json'), '--frames', '1'], wrapper=x)
    case('preview_good', ['preview', p('scene.json'), '--frames', '2', '--save', OUT + '/s.exr'], expect='accept', wrapper=x)

# ---- second audit: pbrt includes, throwing std::filesystem calls, option-sized allocations
os.mkfifo(p('pipe.pbrt'))
write('include_fifo.pbrt', 'Include "pipe.pbrt"\n')
write('import_zero.pbrt', 'Import "/dev/zero"\n')
write('include_long.pbrt', 'Include "%s.pbrt"\n' % LONG)
write('include_self.pbrt', 'Include "include_self.pbrt"\n')
for n in ('include_fifo', 'import_zero', 'include_long', 'include_self'):
    write('pbrt_%s.json' % n, scene(objects__0__file=n + '.pbrt'))
    case('render_pbrt_' + n, render('pbrt_%s.json' % n))
case('bench_render_scenes_long_name', ['bench', 'render', '--scenes', p(LONG)])
case('bench_render_reference_dir_long', ['bench', 'render', '--scene', p('scene.json'), '--time-to-error', '--cycles', 'off',
                                         '--reference-spp', '2', '--reference-dir', p(LONG) + '/x'])
case('bench_render_cycles_fifo', ['bench', 'render', '--scene', p('scene.json'), '--time-to-error', '--cycles', p('fifo.csv')])
case('bench_trace_1e7_strands_of_1e4_segments', ['bench', 'trace', 'furball', '--strands', '10000000', '--segments', '10000'])
case('bench_trace_1e7_strands_of_300_segments', ['bench', 'trace', 'furball', '--strands', '10000000', '--segments', '300'])
case('bench_bsdf_count_max', ['bench', 'bsdf', '--count', '100000000'], message='plans')
write('q_many.csv', open(p('q.csv')).read().splitlines()[0] + '\n' + '0\n' * 6000000)
case('bsdf_in_6e6_rows', ['bsdf', '--in', p('q_many.csv'), '--out', OUT + '/r.csv'], message='plan')
if PREVIEW:
    case('preview_save_long_dir', ['preview', p('scene.json'), '--frames', '1', '--save', p(LONG) + '/s.exr'],
         wrapper=('xvfb-run', '-a'))

# ---- global
case('no_command', [])
case('unknown_command', ['bogus'])
case('version', ['--version'], expect='accept')

# ---- third round: included files planned, --max-host-memory on every planning command
with open(os.path.join(LARGE, 'big.pbrt'), 'wb') as f:
    f.truncate(3 << 29)  # 1.5 GiB, sparse: within the reader's 2 GiB, planned at 114 GiB
write('include_big.pbrt', 'Include "%s"\n' % os.path.join(LARGE, 'big.pbrt'))
write('include_nested.pbrt', 'Include "include_mib.pbrt"\n')
write('include_mib.pbrt', 'Shape "curve" "point3 P" [0 0 0 0 0.1 0 0 0.2 0 0 0.3 0] "float width" [0.01]\n' +
      ' ' * (1 << 20))
for n in ('include_big', 'include_nested'):
    write('pbrt_%s.json' % n, scene(objects__0__file=n + '.pbrt'))
case('render_pbrt_include_1_5_gib', render('pbrt_include_big.json'), message='1.5 GiB of pbrt text plan')
case('render_pbrt_include_over_a_lowered_limit', render('pbrt_include_nested.json', '--max-host-memory', '0.01'),
     message='include_nested.pbrt:1: Include: ')
case('render_pbrt_include_within_the_limit', render('pbrt_include_nested.json'), expect='accept')
# A 512x512 film plans 15 MiB; the GPU renderer's downloads 8.3 MiB more.
LIMIT = ['--res', '512x512', '--max-host-memory', '0.018']
case('render_gpu_downloads_over_a_lowered_limit',
     ['render', p('scene.json'), '-o', OUT + '/out.exr', '--device', 'gpu'] + LIMIT,
     message='more than the limit of 18.4 MiB')
case('render_cpu_within_that_limit', render('scene.json', *LIMIT), expect='accept')
TINY = ['--max-host-memory', '0.000001']
for n, args in [
        ('merge', ['merge', p('seed1.exr'), p('seed2.exr'), '-o', OUT + '/m.exr']),
        ('bsdf', ['bsdf', '--in', p('q.csv'), '--out', OUT + '/r.csv']),
        ('bench_bsdf', ['bench', 'bsdf', '--count', '1000']),
        ('bench_trace', ['bench', 'trace', 'furball', '--strands', '100']),
        ('bench_render', ['bench', 'render', '--scene', p('scene.json')]),
        ('tradeoff', ['tradeoff', p('scene.json'), '--knobs', 'spp', '--device', 'cpu', '-o', OUT + '/t.csv']),
        ('convert', ['convert', p('seed1.exr'), OUT + '/c.png'])]:
    case(n + '_over_a_lowered_limit', args + TINY, message='--max-host-memory GIB raises it')
    case(n + '_max_host_memory_nan', args + ['--max-host-memory', 'nan'], message='--max-host-memory')
case('merge_within_a_raised_limit', ['merge', p('seed1.exr'), p('seed2.exr'), '-o', OUT + '/m.exr',
                                     '--max-host-memory', '64'], expect='accept')
case('convert_within_a_raised_limit', ['convert', p('seed1.exr'), OUT + '/c.png', '--max-host-memory', '64'],
     expect='accept')
if PREVIEW:
    case('preview_over_a_lowered_limit', ['preview', p('scene.json'), '--frames', '1'] + TINY,
         message='--max-host-memory GIB raises it', wrapper=('xvfb-run', '-a'))

print('%d cases, %d failed: %s' % (count, len(failures), ' '.join(failures)))
subprocess.run(['rm', '-rf', ROOT, LARGE])
sys.exit(1 if failures else 0)
