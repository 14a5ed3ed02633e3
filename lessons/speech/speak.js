// The spoken form of each MathML, per language, by the Speech Rule Engine (MathSpeak rules).
// stdin: {"en": [mathml, ...], "fr": [...], ...}; stdout: the same shape with the speech of each.
// Run by python -m lessons.speech --write, with NODE_PATH on the cache folder's node_modules.
const sre = require('speech-rule-engine');

async function main() {
  const chunks = [];
  for await (const chunk of process.stdin) chunks.push(chunk);
  const input = JSON.parse(Buffer.concat(chunks).toString('utf8'));
  const output = {};
  for (const [locale, equations] of Object.entries(input)) {
    await sre.setupEngine({locale, domain: 'mathspeak', style: 'default', modality: 'speech'});
    output[locale] = equations.map((mml) => sre.toSpeech(mml).replace(/\s+/g, ' ').trim());
  }
  process.stdout.write(JSON.stringify(output));
}

main().catch((err) => {
  process.stderr.write(String(err && err.stack ? err.stack : err) + '\n');
  process.exit(1);
});
