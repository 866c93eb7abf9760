-- pandoc filter for docs/build_html.sh.
-- 1. A link to another page, "02_sampling.md#the-step", becomes a link to its HTML page,
--    "02_sampling.html#the-step".  Links with a scheme (https:, mailto:) and links out of docs/
--    ("../README.md") are left alone.
-- 2. The page's first "# " heading becomes its title (shown above the table of contents).
function Link(link)
  local target = link.target
  if not target:match("^%a[%w+.-]*:") and not target:match("^%.%./") then
    link.target = target:gsub("^([^#]*)%.md(#?.*)$", "%1.html%2")
  end
  return link
end

function Pandoc(doc)
  for i, block in ipairs(doc.blocks) do
    if block.t == "Header" and block.level == 1 then
      doc.meta.title = pandoc.MetaInlines(block.content)
      doc.blocks:remove(i)
      break
    end
  end
  return doc
end
