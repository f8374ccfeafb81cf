#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes the small synthetic fixtures of tests/core/io (run with Debian's /usr/bin/python3,
which has numpy and protobuf). The outputs are committed; rerun only to change them."""
import lzma
import os
import pickle
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from hoaproto import make_frame  # noqa: E402


def write(name, data):
    with open(os.path.join(here, name), 'wb') as f:
        f.write(data)


shared = [1, 2]
PLAIN = {
    'none': None, 'true': True, 'false': False, 'small': 7, 'neg': -300, 'big': 2 ** 40,
    'min': -2 ** 63, 'max': 2 ** 63 - 1, 'long': -2 ** 31 - 1, 'float': 3.25, 'text': 'h\u00e9llo \u270b',
    'bytes': b'\x00\x01\xffabc', 'empty': b'', 'long_bytes': bytes(range(256)) * 2,
    'tuples': [(), (1,), (1, 2), (1, 2, 3), (1, 2, 3, 4)], 'nested': [1, [2, [3, {'k': 'v'}]]],
    'shared': [shared, shared], 7: 'int key', (1, 'a'): 'tuple key',
}

ARRAYS = {
    'u1': np.arange(6, dtype=np.uint8).reshape(2, 3),
    'i8': np.array([-1, 2 ** 40], dtype=np.int64),
    'f4': np.array([[0.5, -1.25], [3, 4]], dtype=np.float32),
    'f8': np.array([1e300, -0.0]),
    'b1': np.array([True, False, True]),
    'i4': np.array([-5, 6], dtype=np.int32),
    'fortran': np.asfortranarray(np.arange(24, dtype=np.int64).reshape(2, 3, 4)),
    'bigendian': np.array([1.5, 2.5], dtype='>f8'),
    'zero_d': np.array(3.5, dtype=np.float32),
    'empty': np.zeros((0, 3), np.float32),
    'np_u8': np.uint8(200), 'np_i64': np.int64(-9), 'np_f32': np.float32(0.25),
    'np_f64': np.float64(-2.5), 'np_bool': np.bool_(True), 'np_str': np.str_('/data/0048/x\n'),
}

for protocol in (2, 3, 4, 5):
    write(f'plain_p{protocol}.pkl', pickle.dumps(PLAIN, protocol=protocol))
    write(f'numpy_p{protocol}.pkl', pickle.dumps(ARRAYS, protocol=protocol))


class Exploit:
    """Unpickling this with pickle.load would run a shell command."""

    def __reduce__(self):
        return (os.system, ('touch /tmp/handprobe-pwned',))


write('exploit_os_system_p2.pkl', pickle.dumps([b'x', Exploit()], protocol=2))
write('exploit_os_system_p4.pkl', pickle.dumps([b'x', Exploit()], protocol=4))

# An HOA list as the EPIC release stores it, one message per frame, from the protobuf module.
frames = [
    make_frame('P01_01', 1, [], []),
    make_frame('P01_01', 2, [(0.1, 0.2, 0.3, 0.4, 0.9, 3, 0.05, -0.02, 1)], [(0.2, 0.25, 0.5, 0.6, 0.7)]),
    make_frame('P01_01', 3, [(0.5, 0.5, 0.75, 1.0, 0.5, 0, 0.0, 0.0, 0),
                             (0.0, 0.1, 0.2, 0.3, 0.125, 4, -1.0, 1.0, 1)],
               [(0.0, 0.0, 1.0, 1.0, 0.01), (0.3, 0.3, 0.4, 0.4, 0.0)]),
]
raw = [f.SerializeToString() for f in frames]
write('hoa_p2.pkl', pickle.dumps(raw, protocol=2))
write('hoa_p4.pkl', pickle.dumps(raw, protocol=4))

# .npy files: versions 1, 2 and 3 of the header.
for version in ((1, 0), (2, 0), (3, 0)):
    with open(os.path.join(here, f'f4_v{version[0]}.npy'), 'wb') as f:
        np.lib.format.write_array(f, np.arange(12, dtype=np.float32).reshape(3, 4) / 4, version=version)
np.save(os.path.join(here, 'u1.npy'), np.arange(10, dtype=np.uint8))
np.save(os.path.join(here, 'i8_fortran.npy'), np.asfortranarray(np.arange(6, dtype=np.int64).reshape(2, 3)))
np.save(os.path.join(here, 'f8_bigendian.npy'), np.array([0.5, -2.0], dtype='>f8'))

# A small xz stream (lzma.compress defaults: FORMAT_XZ, preset 6).
write('hello.xz', lzma.compress(b'hello, handprobe\n' * 10))
