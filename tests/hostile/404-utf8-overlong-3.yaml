name: à€¯
