// How both pages name generations: counted from 0, as the protocol, the candidate ids (g0c3 is
// in generation 0), scores.csv and report.json count them, so that what a person reads on a
// page is what they find in an export.

/** "generation 1 of 0–2", or "not started" before the first generation (-1). */
export function generationOf(generation, generations) {
  if (generation < 0) return 'not started';
  if (generations <= 1) return `generation ${generation} (the only one)`;
  return `generation ${generation} of 0–${generations - 1}`;
}

/** "Generation 1 of 0–2" at the start of a sentence or a heading. */
export function GenerationOf(generation, generations) {
  const text = generationOf(generation, generations);
  return text[0].toUpperCase() + text.slice(1);
}
