// Search results on the course site: the summary of a hit is a 240-character window of the page's text, in
// which formulas appear as TeX (\( ... \)). Drop a formula the window cut in half, then let MathJax typeset
// the rest, so a summary shows math as the pages do.
(() => {
  if (typeof Search === "undefined" || !Search.makeSearchSummary) return;
  const original = Search.makeSearchSummary;
  const trimCut = (text, open, close) => {
    const firstClose = text.indexOf(close);
    const firstOpen = text.indexOf(open);
    if (firstClose !== -1 && (firstOpen === -1 || firstClose < firstOpen)) text = "..." + text.slice(firstClose + 2);
    const lastOpen = text.lastIndexOf(open);
    if (lastOpen !== -1 && lastOpen > text.lastIndexOf(close)) text = text.slice(0, lastOpen).trimEnd() + "...";
    return text;
  };
  Search.makeSearchSummary = (htmlText, keywords, anchor) => {
    const summary = original(htmlText, keywords, anchor);
    if (!summary) return summary;
    summary.textContent = trimCut(trimCut(summary.textContent, "\\(", "\\)"), "\\[", "\\]");
    summary.classList.add("tex2jax_process");
    setTimeout(() => {
      if (window.MathJax && MathJax.startup && MathJax.startup.promise)
        MathJax.startup.promise.then(() => MathJax.typesetPromise([summary]));
    }, 0);
    return summary;
  };
})();
