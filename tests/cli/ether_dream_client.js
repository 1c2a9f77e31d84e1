// Streams a known frame to an Ether Dream with the third-party npm client @laser-dac/ether-dream
// (ETHER_ADDRESS=HOST:PORT points it at the DAC), then stops it (an emergency stop) and
// writes the points the client meant to send, as it encodes them, one "x y r g b i" a line: the
// frame's points converted by the package's own convert functions, then through its own 16-bit
// writers (so its quirks are the expectation, not ours).
//   node ether_dream_client.js EXPECTED_OUT SECONDS POINT_RATE
const fs = require('fs');
const { EtherDream } = require('@laser-dac/ether-dream');
const write = require('@laser-dac/ether-dream/dist/write');

const [out, seconds, rate] = [process.argv[2], Number(process.argv[3]), Number(process.argv[4])];

// A square traced by 100 points, colours changing along it (relative units, 0..1).
const frame = [];
for (let k = 0; k < 100; k++) {
  const t = k / 100;
  const side = Math.floor(t * 4), f = (t * 4) % 1;
  const x = [f, 1, 1 - f, 0][side], y = [0, f, 1, 1 - f][side];
  frame.push({ x: 0.1 + 0.8 * x, y: 0.1 + 0.8 * y, r: t, g: 1 - t, b: (k % 10) / 10 });
}

const dac = new EtherDream();
// What the client writes for a point: its own 16-bit encodings, decoded as the DAC reads them.
const u16 = (s) => s.charCodeAt(0) | (s.charCodeAt(1) << 8);
const s16 = (s) => { const v = u16(s); return v >= 32768 ? v - 65536 : v; };
const expected = frame.map((p) => {
  const q = dac.convertPoint(p);
  return [s16(write.writeSignedInt16(q.x)), s16(write.writeSignedInt16(q.y)),
          u16(write.writeUnsignedInt16(q.r)), u16(write.writeUnsignedInt16(q.g)),
          u16(write.writeUnsignedInt16(q.b)), u16(write.writeUnsignedInt16(0))].join(' ');
});
fs.writeFileSync(out, expected.join('\n') + '\n');

(async () => {
  if (!(await dac.start())) {
    console.error('could not connect to the DAC at', process.env.ETHER_ADDRESS);
    process.exit(1);
  }
  dac.stream({ points: frame }, rate);
  // The emergency stop the package's stop() sends, then away once the DAC has answered it (its
  // stop() closes the socket under its own stream loop, which then fails).
  setTimeout(() => dac.connection.sendEmergencyStop(() => process.exit(0)), seconds * 1000);
})();
