# Generated inputs for clutter.tsv (sourced by run.sh with $IN set): images made with oiiotool
# (openimageio-tools) and patched, FIFOs, links to devices, a directory.
mkdir -p "$IN/clutter"
# An uncompressed half-float EXR ends with its last scanline, channels B, G, R one after another:
# its last two bytes are R of the bottom-right pixel; 0x7e00 is a half NaN, 0x7c00 +infinity.
oiiotool --pattern constant:color=0.2,0.5,0.9 8x8 3 -d half --compression none -o "$IN/clutter/nan.exr"
cp "$IN/clutter/nan.exr" "$IN/clutter/inf.exr"
clutter_exr_bytes=$(wc -c <"$IN/clutter/nan.exr")
printf '\000\176' | dd of="$IN/clutter/nan.exr" bs=1 seek=$((clutter_exr_bytes - 2)) conv=notrunc status=none
printf '\000\174' | dd of="$IN/clutter/inf.exr" bs=1 seek=$((clutter_exr_bytes - 2)) conv=notrunc status=none
# A JPEG cut after 3000 of its ~20,000 bytes: libjpeg fills the rest with grey and warns.
oiiotool --pattern noise:type=uniform:min=0:max=1 128x96 3 -d uint8 -o "$IN/clutter/noise.jpg"
head -c 3000 "$IN/clutter/noise.jpg" >"$IN/clutter/truncated.jpg"
# A PNG cut inside its image data: libpng's error comes in several lines (and on stderr).
oiiotool --pattern noise:type=uniform:min=0:max=1 64x64 3 -d uint8 -o "$IN/clutter/noise.png"
head -c 400 "$IN/clutter/noise.png" >"$IN/clutter/truncated.png"
# A PNG whose header claims 100000 x 100000 pixels (IHDR width/height patched, CRC recomputed).
python3 - "$IN/clutter/noise.png" "$IN/clutter/huge.png" <<'PY'
import struct, sys, zlib
data = bytearray(open(sys.argv[1], 'rb').read())
assert data[12:16] == b'IHDR'
data[16:24] = struct.pack('>II', 100000, 100000)
data[29:33] = struct.pack('>I', zlib.crc32(bytes(data[12:29])) & 0xffffffff)
open(sys.argv[2], 'wb').write(data)
PY
# A 32-bit id buffer, as render --aov id writes it: no colour.
oiiotool --pattern constant:color=7 4x4 1 -d uint32 -o "$IN/clutter/ids.exr"
ln -s /dev/zero "$IN/clutter/zero.png"
mkfifo "$IN/clutter/fifo.png"
mkdir "$IN/clutter/dir.png"
head -c 1000 /dev/urandom >"$IN/clutter/random.png"
: >"$IN/clutter/empty.jpg"
unset clutter_exr_bytes
# A GIF whose logical screen is 60000 x 60000 (OIIO's GIF reader would allocate it while opening).
printf 'GIF89a\x60\xea\x60\xea\x80\x00\x00\x00\x00\x00\xff\xff\xff;' >"$IN/clutter/huge.gif"
