//! Reads back the ScalarVariables of a modelDescription.xml written by the
//! FMI layer (for the documentation page and the SSP connectors).

#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: String,
    pub causality: String,
    pub variability: String,
    pub description: String,
    pub type_name: String,
    pub unit: String,
    pub start: String,
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// The value of attribute `name` in the start tag `tag`.
pub fn attribute(tag: &str, name: &str) -> Option<String> {
    let pattern = format!(" {name}=\"");
    let start = tag.find(&pattern)? + pattern.len();
    let end = tag[start..].find('"')? + start;
    Some(unescape(&tag[start..end]))
}

/// Every ScalarVariable, in document order.
pub fn scalar_variables(xml: &str) -> Vec<ScalarVariable> {
    let mut out = Vec::new();
    let mut rest = xml;
    while let Some(i) = rest.find("<ScalarVariable") {
        rest = &rest[i..];
        let head_end = rest.find('>').unwrap_or(rest.len());
        let head = &rest[..head_end];
        let body_end = rest.find("</ScalarVariable>").unwrap_or(head_end);
        let body = &rest[head_end..body_end];
        let get = |tag: &str, n: &str| attribute(tag, n).unwrap_or_default();
        let mut v = ScalarVariable {
            name: get(head, "name"),
            value_reference: get(head, "valueReference"),
            causality: attribute(head, "causality").unwrap_or_else(|| "local".into()),
            variability: attribute(head, "variability").unwrap_or_else(|| "continuous".into()),
            description: get(head, "description"),
            ..ScalarVariable::default()
        };
        for type_name in ["Real", "Integer", "Boolean", "String"] {
            if let Some(t) = body.find(&format!("<{type_name}")) {
                let tag_end = body[t..].find('>').map_or(body.len(), |e| t + e);
                let tag = &body[t..tag_end];
                v.type_name = type_name.into();
                v.unit = get(tag, "unit");
                v.start = get(tag, "start");
                break;
            }
        }
        out.push(v);
        rest = &rest[head_end..];
    }
    out
}

pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_variables_back() {
        let xml = r#"<ModelVariables>
  <ScalarVariable name="der(p_x)" valueReference="300" description="a &lt;b&gt; &amp; c">
    <Real unit="m/s" derivative="3"/>
  </ScalarVariable>
  <ScalarVariable name="reference" valueReference="50" causality="parameter" variability="fixed">
    <Integer start="1"/>
  </ScalarVariable>
</ModelVariables>"#;
        let v = scalar_variables(xml);
        assert_eq!(v.len(), 2);
        assert_eq!(v[0].name, "der(p_x)");
        assert_eq!(v[0].description, "a <b> & c");
        assert_eq!(v[0].unit, "m/s");
        assert_eq!(v[0].causality, "local");
        assert_eq!(v[1].type_name, "Integer");
        assert_eq!(v[1].start, "1");
    }
}
