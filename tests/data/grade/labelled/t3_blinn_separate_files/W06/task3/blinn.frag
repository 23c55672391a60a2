precision highp float;
varying vec3 point_color;
varying vec4 point_position;
varying vec3 normal_vector;
uniform vec3 light_position;

vec3 BlinnPhongReflection(vec3 C, vec3 L, vec3 N, vec3 V)
{
	vec3 H = normalize(L + V);
	float dd = max(dot(N, L), 0.0);
	float ds = 0.0;
	if (dd > 0.0)
		ds = pow(max(dot(N, H), 0.0), 64.0);
	return C * (0.25 + 0.55 * dd + 0.7 * ds);
}

void main()
{
	vec3 N = normalize(normal_vector);
	vec3 L = normalize(light_position - point_position.xyz);
	vec3 V = normalize(-point_position.xyz);
	gl_FragColor = vec4(BlinnPhongReflection(point_color, L, N, V), 1.0);
}
