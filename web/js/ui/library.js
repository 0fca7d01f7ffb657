// The drill library: the minimal pairs of the paper's Table 2 and groups of syllables to practise
// (GET /api/v1/library). The server holds the list so the child page and the therapist page agree on it.

const kLibraryPath = '/api/v1/library';

// Resolves to {pairs:[{id, a, b, contrast, paper_discrimination}], groups:[{id, name_en, name_zh, texts}]}.
// Rejects with an Error whose message is the server's detail (status and error code attached) or the network
// failure, so a page can show it as is.
export async function fetchLibrary({ signal } = {}) {
  let response;
  try {
    response = await fetch(kLibraryPath, { headers: { Accept: 'application/json' }, signal });
  } catch (error) {
    if (error.name === 'AbortError') throw error;
    throw new Error(`library: cannot reach the server (${error.message})`);
  }
  const body = await response.json().catch(() => null);
  if (!response.ok) {
    const detail = body?.detail || `${kLibraryPath} answered HTTP ${response.status}`;
    throw Object.assign(new Error(detail), { status: response.status, code: body?.error });
  }
  if (!body || !Array.isArray(body.pairs) || !Array.isArray(body.groups)) {
    throw new Error(`library: ${kLibraryPath} did not answer {pairs, groups}`);
  }
  return body;
}

// "zī / zhī": the two texts of a minimal pair in the library's order.
export function pairLabel(pair) {
  return `${pair.a} / ${pair.b}`;
}

// A group's name in the given UI language, the other language when that one is missing.
export function groupName(group, lang) {
  return (lang === 'zh' ? group.name_zh || group.name_en : group.name_en || group.name_zh) || group.id;
}
